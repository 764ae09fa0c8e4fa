#include "viewer/wireframe.h"

#include <algorithm>
#include <cstdint>

#include "gpu/program.h"
#include "gpu/shader_variant.h"

namespace shadelab::viewer {
namespace {

// The mesh's undirected edges, each once, as pairs of vertex indices.
std::vector<std::uint32_t> edgeIndices(const Mesh& mesh) {
    std::vector<std::uint64_t> edges;
    edges.reserve(mesh.indices.size());
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
        for (int e = 0; e < 3; ++e) {
            const std::uint32_t a = mesh.indices[t + static_cast<std::size_t>(e)];
            const std::uint32_t b = mesh.indices[t + static_cast<std::size_t>((e + 1) % 3)];
            edges.push_back(std::uint64_t{std::min(a, b)} << 32 | std::max(a, b));
        }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    std::vector<std::uint32_t> lines;
    lines.reserve(edges.size() * 2);
    for (const std::uint64_t edge : edges) {
        lines.push_back(static_cast<std::uint32_t>(edge >> 32));
        lines.push_back(static_cast<std::uint32_t>(edge & 0xffffffffu));
    }
    return lines;
}

} // namespace

WireframeOverlay::~WireframeOverlay() {
    for (GpuEdges& edges : meshes_) {
        gl_.DeleteVertexArrays(1, &edges.vertexArray);
        gl_.DeleteBuffers(2, edges.buffers);
    }
    if (program_) gl_.DeleteProgram(program_);
}

void WireframeOverlay::prepare(const Scene& scene) {
    program_ = gpu::buildProgram(gl_, "wireframe.vert", "wireframe.frag", gpu::ShaderVariant{});
    mvMatrix_ = gl_.GetUniformLocation(program_, "uMVMatrix");
    pMatrix_ = gl_.GetUniformLocation(program_, "uPMatrix");
    wireColor_ = gl_.GetUniformLocation(program_, "uWireColor");

    for (const Mesh& mesh : scene.meshes) {
        GpuEdges edges;
        const std::vector<std::uint32_t> lines = edgeIndices(mesh);
        gl_.GenVertexArrays(1, &edges.vertexArray);
        gl_.BindVertexArray(edges.vertexArray);
        gl_.GenBuffers(2, edges.buffers);
        gl_.BindBuffer(GL_ARRAY_BUFFER, edges.buffers[0]);
        gl_.BufferData(GL_ARRAY_BUFFER,
                       static_cast<GLsizeiptr>(mesh.positions.size() * sizeof(vec3)),
                       mesh.positions.data(), GL_STATIC_DRAW);
        gl_.EnableVertexAttribArray(gpu::kPositionLocation);
        gl_.VertexAttribPointer(gpu::kPositionLocation, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
        gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, edges.buffers[1]);
        gl_.BufferData(GL_ELEMENT_ARRAY_BUFFER,
                       static_cast<GLsizeiptr>(lines.size() * sizeof(std::uint32_t)), lines.data(),
                       GL_STATIC_DRAW);
        edges.indexCount = static_cast<GLsizei>(lines.size());
        gl_.BindVertexArray(0);
        meshes_.push_back(edges);
    }
    gl_.check("uploading the wireframe");
}

void WireframeOverlay::draw(const Scene& scene, const Frame& frame) {
    if (!program_) prepare(scene);
    gl_.UseProgram(program_);
    const mat4 pMatrix(frame.clipFromEye);
    gl_.UniformMatrix4fv(pMatrix_, 1, GL_FALSE, glm::value_ptr(pMatrix));
    // Near-black lines read on every surface colour the lecture's scenes have.
    const vec4 wireColor(0.05f, 0.05f, 0.05f, 1.0f);
    gl_.Uniform4fv(wireColor_, 1, glm::value_ptr(wireColor));
    gl_.Enable(GL_DEPTH_TEST);
    gl_.DepthFunc(GL_LEQUAL);
    gl_.DepthMask(GL_FALSE);
    gl_.Disable(GL_BLEND);
    for (const Instance& instance : scene.instances) {
        const GpuEdges& edges = meshes_[static_cast<std::size_t>(instance.mesh)];
        if (edges.indexCount == 0) continue;
        const mat4 mvMatrix(instanceMatrices(frame, instance).eyeFromModel);
        gl_.UniformMatrix4fv(mvMatrix_, 1, GL_FALSE, glm::value_ptr(mvMatrix));
        gl_.BindVertexArray(edges.vertexArray);
        gl_.DrawElements(GL_LINES, edges.indexCount, GL_UNSIGNED_INT, nullptr);
    }
    gl_.BindVertexArray(0);
    gl_.DepthMask(GL_TRUE);
    gl_.DepthFunc(GL_LESS);
    gl_.check("drawing the wireframe");
}

} // namespace shadelab::viewer
