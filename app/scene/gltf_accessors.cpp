#include "scene/gltf_accessors.h"

#include <algorithm>
#include <cstring>

#include "scene/gltf_loader.h"

namespace shadelab {
namespace {

// Counts above this are refused before anything is allocated for them: 2^26 elements is far
// beyond any model shadelab is meant for and keeps one attribute array under 1 GiB.
constexpr std::size_t kMaxElements = std::size_t{1} << 26;

int componentCount(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR:
        return 1;
    case TINYGLTF_TYPE_VEC2:
        return 2;
    case TINYGLTF_TYPE_VEC3:
        return 3;
    case TINYGLTF_TYPE_VEC4:
        return 4;
    default:
        return 0; // matrices are not vertex attributes shadelab reads
    }
}

int componentSize(int componentType) {
    switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
        return 4;
    default:
        return 0;
    }
}

template <typename T> T load(const unsigned char* p) {
    T value;
    std::memcpy(&value, p, sizeof value); // glTF data need not be aligned in memory
    return value;
}

// One component as a number, with glTF's normalisation rules (2.0 spec, 3.11): signed
// normalised values map c / (2^(b-1) - 1) clamped to -1, unsigned ones c / (2^b - 1).
double decodeComponent(const unsigned char* p, int componentType, bool normalized) {
    switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
        const double c = load<std::int8_t>(p);
        return normalized ? std::max(c / 127.0, -1.0) : c;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
        const double c = load<std::uint8_t>(p);
        return normalized ? c / 255.0 : c;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
        const double c = load<std::int16_t>(p);
        return normalized ? std::max(c / 32767.0, -1.0) : c;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        const double c = load<std::uint16_t>(p);
        return normalized ? c / 65535.0 : c;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        return load<std::uint32_t>(p);
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
        return load<float>(p);
    default:
        return 0.0;
    }
}

} // namespace

struct GltfAccessorReader::Layout {
    const tinygltf::Accessor* accessor = nullptr;
    int components = 0;          // per element
    int size = 0;                // bytes of one component
    std::size_t count = 0;       // elements
    std::size_t elementSize = 0; // bytes of one element
    std::size_t stride = 0;      // bytes from one element to the next in its buffer view
};

GltfAccessorReader::GltfAccessorReader(const tinygltf::Model& model, std::string file,
                                       std::uint64_t inputBytes)
    : model_(model), file_(std::move(file)), inputBytes_(inputBytes),
      valuesLeft_(decodedValueBudget(inputBytes)) {}

void GltfAccessorReader::chargeValues(std::uint64_t values, const std::string& what) {
    if (values > valuesLeft_)
        fail("{}: asks for {} more decoded values, past shadelab's budget for this file of {} "
             "(2^22 + 2 per byte of its {} input bytes; docs/hostile.md)",
             what, values, decodedValueBudget(inputBytes_), inputBytes_);
    valuesLeft_ -= values;
}

void GltfAccessorReader::checkBufferRange(int bufferViewIndex, std::size_t offset,
                                          std::size_t stride, std::size_t count,
                                          std::size_t elementSize, const std::string& what) const {
    if (bufferViewIndex < 0 || bufferViewIndex >= static_cast<int>(model_.bufferViews.size()))
        fail("{}: buffer view {} does not exist", what, bufferViewIndex);
    const tinygltf::BufferView& view = model_.bufferViews[bufferViewIndex];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model_.buffers.size()))
        fail("{}: buffer view {} names buffer {}, which does not exist", what, bufferViewIndex,
             view.buffer);
    const std::size_t bufferSize = model_.buffers[view.buffer].data.size();
    if (view.byteOffset > bufferSize || view.byteLength > bufferSize - view.byteOffset)
        fail("{}: buffer view {} (bytes {}..{}) runs past the end of buffer {} ({} bytes)", what,
             bufferViewIndex, view.byteOffset, view.byteOffset + view.byteLength, view.buffer,
             bufferSize);
    if (count == 0) return;
    // The last element ends at offset + stride * (count - 1) + elementSize.
    if (offset > view.byteLength || elementSize > view.byteLength - offset ||
        (count - 1) > (view.byteLength - offset - elementSize) / stride)
        fail("{}: {} elements of {} bytes with stride {} from byte {} do not fit buffer view {} "
             "({} bytes)",
             what, count, elementSize, stride, offset, bufferViewIndex, view.byteLength);
}

// Everything the accessor reads is checked before anything is allocated for it.
GltfAccessorReader::Layout GltfAccessorReader::checkedLayout(int index,
                                                             const std::string& label) const {
    Layout layout;
    const tinygltf::Accessor& accessor = model_.accessors[index];
    layout.accessor = &accessor;
    layout.components = componentCount(accessor.type);
    layout.size = componentSize(accessor.componentType);
    if (layout.components == 0 || layout.size == 0)
        fail("{}: unsupported type {} / component type {}", label, accessor.type,
             accessor.componentType);
    if (accessor.count > kMaxElements)
        fail("{}: {} elements is more than shadelab's limit of {}", label, accessor.count,
             kMaxElements);

    layout.count = accessor.count;
    layout.elementSize = static_cast<std::size_t>(layout.components) * layout.size;
    layout.stride = layout.elementSize;
    if (accessor.bufferView >= 0) {
        const tinygltf::BufferView* view =
            accessor.bufferView < static_cast<int>(model_.bufferViews.size())
                ? &model_.bufferViews[accessor.bufferView]
                : nullptr;
        if (view && view->byteStride) layout.stride = view->byteStride;
        if (layout.stride < layout.elementSize)
            fail("{}: byte stride {} is smaller than an element ({} bytes)", label, layout.stride,
                 layout.elementSize);
        checkBufferRange(accessor.bufferView, accessor.byteOffset, layout.stride, layout.count,
                         layout.elementSize, label);
    }
    return layout;
}

void GltfAccessorReader::decodeDense(const Layout& layout, std::vector<double>& values) const {
    const tinygltf::Accessor& accessor = *layout.accessor;
    const tinygltf::BufferView* view = &model_.bufferViews[accessor.bufferView];
    const unsigned char* base =
        model_.buffers[view->buffer].data.data() + view->byteOffset + accessor.byteOffset;
    for (std::size_t i = 0; i < layout.count; ++i)
        for (int c = 0; c < layout.components; ++c)
            values[i * layout.components + c] =
                decodeComponent(base + i * layout.stride + c * layout.size, accessor.componentType,
                                accessor.normalized);
}

void GltfAccessorReader::applySparse(const Layout& layout, const std::string& label,
                                     std::vector<double>& values) const {
    const tinygltf::Accessor& accessor = *layout.accessor;
    const std::size_t count = layout.count;
    const std::size_t elementSize = layout.elementSize;
    const int components = layout.components;
    const auto& sparse = accessor.sparse;
    if (sparse.count < 0 || static_cast<std::size_t>(sparse.count) > count)
        fail("{}: sparse count {} exceeds the accessor's {} elements", label, sparse.count, count);
    const int indexSize = componentSize(sparse.indices.componentType);
    if (indexSize == 0 || sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
        sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
        sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_SHORT)
        fail("{}: sparse indices have component type {}, not an unsigned integer", label,
             sparse.indices.componentType);
    const auto n = static_cast<std::size_t>(sparse.count);
    checkBufferRange(sparse.indices.bufferView, static_cast<std::size_t>(sparse.indices.byteOffset),
                     indexSize, n, indexSize, label + " sparse indices");
    checkBufferRange(sparse.values.bufferView, static_cast<std::size_t>(sparse.values.byteOffset),
                     elementSize, n, elementSize, label + " sparse values");
    const auto& indexView = model_.bufferViews[sparse.indices.bufferView];
    const auto& valueView = model_.bufferViews[sparse.values.bufferView];
    const unsigned char* indexBase = model_.buffers[indexView.buffer].data.data() +
                                     indexView.byteOffset + sparse.indices.byteOffset;
    const unsigned char* valueBase = model_.buffers[valueView.buffer].data.data() +
                                     valueView.byteOffset + sparse.values.byteOffset;
    for (std::size_t i = 0; i < n; ++i) {
        const auto target = static_cast<std::size_t>(
            decodeComponent(indexBase + i * indexSize, sparse.indices.componentType, false));
        if (target >= count)
            fail("{}: sparse index {} is out of range ({} elements)", label, target, count);
        for (int c = 0; c < components; ++c)
            values[target * components + c] =
                decodeComponent(valueBase + i * elementSize + c * layout.size,
                                accessor.componentType, accessor.normalized);
    }
}

std::vector<double> GltfAccessorReader::readAccessor(int index, int& components,
                                                     const std::string& what) {
    if (index < 0 || index >= static_cast<int>(model_.accessors.size()))
        fail("{}: accessor {} does not exist", what, index);
    const std::string label = fmt::format("{} (accessor {})", what, index);
    const Layout layout = checkedLayout(index, label);
    components = layout.components;
    chargeValues(std::uint64_t{layout.count} * static_cast<std::uint64_t>(components), label);
    // No buffer view: zeros (spec 3.6.2.3).
    std::vector<double> values(layout.count * components, 0.0);
    if (layout.accessor->bufferView >= 0) decodeDense(layout, values);
    if (layout.accessor->sparse.isSparse) applySparse(layout, label, values);
    return values;
}

std::vector<float> GltfAccessorReader::readFloats(int index, int components,
                                                  const std::string& what) {
    int actual = 0;
    const std::vector<double> values = readAccessor(index, actual, what);
    if (actual != components)
        fail("{} (accessor {}): has {} components per element, expected {}", what, index, actual,
             components);
    std::vector<float> out(values.size());
    std::transform(values.begin(), values.end(), out.begin(),
                   [](double v) { return static_cast<float>(v); });
    return out;
}

std::vector<std::uint32_t> GltfAccessorReader::readIndices(int index, const std::string& what) {
    if (index < 0 || index >= static_cast<int>(model_.accessors.size()))
        fail("{}: accessor {} does not exist", what, index);
    const int type = model_.accessors[index].componentType;
    if (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        fail("{} (accessor {}): indices must be unsigned integers, not component type {}", what,
             index, type);
    int components = 0;
    const std::vector<double> values = readAccessor(index, components, what);
    if (components != 1) fail("{} (accessor {}): indices must be scalars", what, index);
    std::vector<std::uint32_t> out(values.size());
    std::transform(values.begin(), values.end(), out.begin(),
                   [](double v) { return static_cast<std::uint32_t>(v); });
    return out;
}

} // namespace shadelab
