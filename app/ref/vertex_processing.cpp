#include "ref/vertex_processing.h"

#include "scene/normals.h"
#include "shading/draw_plan.h"
#include "shading/lighting.h"

namespace shadelab::ref {

namespace {

template <typename T> struct Uniforms {
    glm::mat<4, 4, T> mvMatrix;  // uMVMatrix
    glm::mat<4, 4, T> pMvMatrix; // uPMatrix * uMVMatrix, evaluated left to right as GLSL does
    glm::mat<3, 3, T> nMatrix;   // uNMatrix
};

template <typename T> Uniforms<T> uniformsOf(const Frame& frame, const InstanceMatrices& matrices) {
    // Float: the same casts gpu::Renderer makes before glUniformMatrix*fv.
    Uniforms<T> u;
    u.mvMatrix = glm::mat<4, 4, T>(matrices.eyeFromModel);
    u.nMatrix = glm::mat<3, 3, T>(matrices.normalEyeFromModel);
    u.pMvMatrix = glm::mat<4, 4, T>(frame.clipFromEye) * u.mvMatrix;
    return u;
}

// passSurfaceAttributes() of attributes.vert.glsl.
template <typename T>
void passSurfaceAttributes(const Mesh& mesh, const Material& material, const VaryingLayout& layout,
                           std::uint32_t source, ClipVertex<T>& out) {
    if (layout.texcoord >= 0) {
        const vec2 uv = mesh.texcoords[material.baseColorTexCoord][source];
        out.varyings[layout.texcoord] = static_cast<T>(uv.x);
        out.varyings[layout.texcoord + 1] = static_cast<T>(uv.y);
    }
    if (layout.color >= 0)
        for (int c = 0; c < 4; ++c)
            out.varyings[layout.color + c] = static_cast<T>(mesh.colors[source][c]);
}

VaryingLayout layoutFor(ShadingMode mode, bool textured, bool colored) {
    VaryingLayout layout;
    const auto take = [&](int n) {
        const int at = layout.count;
        layout.count += n;
        return at;
    };
    if (mode == ShadingMode::Gouraud) layout.lightWeighting = take(3);
    if (mode == ShadingMode::Phong) {
        layout.normalEye = take(3);
        layout.positionEye = take(3);
    }
    if (textured) layout.texcoord = take(2);
    if (colored) layout.color = take(4);
    return layout;
}

// flat.vert: every triangle has its own vertices carrying its centroid and face normal.
template <typename T>
void flatVertices(const Mesh& source, const Material& material, const Frame& frame,
                  const Uniforms<T>& u, VertexStageOutput<T>& out) {
    using V3 = glm::vec<3, T>;
    using V4 = glm::vec<4, T>;
    const Mesh mesh = unshareVertices(source);
    const FaceAttributes faces = faceAttributes(mesh);
    out.vertices.resize(mesh.positions.size());
    out.indices = mesh.indices;
    out.flatLightWeighting.resize(mesh.triangleCount());
    for (std::size_t t = 0; t < out.flatLightWeighting.size(); ++t) {
        // The lighting model once per triangle: all three vertices compute the same value.
        const V4 centroidEye4 = u.mvMatrix * V4(V3(faces.centroids[3 * t]), T(1));
        const V3 faceNormalEye = glm::normalize(u.nMatrix * V3(faces.normals[3 * t]));
        out.flatLightWeighting[t] =
            phongLightWeighting(V3(V3(centroidEye4) / centroidEye4.w), faceNormalEye, frame);
    }
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        out.vertices[i].positionClip = u.pMvMatrix * V4(V3(mesh.positions[i]), T(1));
        passSurfaceAttributes(mesh, material, out.layout, static_cast<std::uint32_t>(i),
                              out.vertices[i]);
    }
}

// gouraud.vert's and phong.vert's own varyings of vertex i: the light weighting, or the
// normal and position in eye space.
template <typename T>
void eyeVaryings(const Mesh& source, const Mesh& mesh, const Frame& frame, const Uniforms<T>& u,
                 const VaryingLayout& layout, std::size_t i, ClipVertex<T>& vertex) {
    using V3 = glm::vec<3, T>;
    using V4 = glm::vec<4, T>;
    const V4 vertexPositionEye4 = u.mvMatrix * V4(V3(mesh.positions[i]), T(1));
    const V3 vertexPositionEye3 = V3(vertexPositionEye4) / vertexPositionEye4.w;
    // NORMALS_AS_GIVEN (a subdivided mesh's, Phong's interpolated already): not renormalised.
    const V3 vertexNormalEye = source.normalsAsInterpolated
                                   ? V3(u.nMatrix * V3(mesh.normals[i]))
                                   : V3(glm::normalize(u.nMatrix * V3(mesh.normals[i])));
    if (frame.mode == ShadingMode::Gouraud) {
        const V3 lightWeighting =
            phongLightWeighting(V3(vertexPositionEye3), V3(vertexNormalEye), frame);
        for (int c = 0; c < 3; ++c)
            vertex.varyings[layout.lightWeighting + c] = lightWeighting[c];
    } else {
        for (int c = 0; c < 3; ++c) {
            vertex.varyings[layout.normalEye + c] = vertexNormalEye[c];
            vertex.varyings[layout.positionEye + c] = vertexPositionEye3[c];
        }
    }
}

// Gouraud and Phong: the layout gpu::Renderer uploads for frame.normals.
template <typename T>
void smoothVertices(const Mesh& source, const Material& material, const Frame& frame,
                    const Uniforms<T>& u, VertexStageOutput<T>& out) {
    using V3 = glm::vec<3, T>;
    using V4 = glm::vec<4, T>;
    Mesh withVertexNormals;
    const bool fileNormals =
        (frame.normals == NormalSource::File || source.normalsAsInterpolated) &&
        !source.normals.empty();
    if (!fileNormals) withVertexNormals = withNormals(source, frame.normals);
    const Mesh& mesh = fileNormals ? source : withVertexNormals;
    out.indices = mesh.indices;
    out.vertices.resize(mesh.positions.size());
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        ClipVertex<T>& vertex = out.vertices[i];
        eyeVaryings(source, mesh, frame, u, out.layout, i, vertex);
        vertex.positionClip = u.pMvMatrix * V4(V3(mesh.positions[i]), T(1));
        passSurfaceAttributes(mesh, material, out.layout, static_cast<std::uint32_t>(i), vertex);
    }
}

} // namespace

template <typename T>
VertexStageOutput<T> processVertices(const Mesh& source, const Material& material,
                                     const Frame& frame, const InstanceMatrices& matrices) {
    const Uniforms<T> u = uniformsOf<T>(frame, matrices);
    VertexStageOutput<T> out;
    out.layout = layoutFor(frame.mode, drawIsTextured(source, material), !source.colors.empty());
    if (frame.mode == ShadingMode::Flat)
        flatVertices(source, material, frame, u, out);
    else
        smoothVertices(source, material, frame, u, out);
    return out;
}

template VertexStageOutput<double> processVertices<double>(const Mesh&, const Material&,
                                                           const Frame&, const InstanceMatrices&);
template VertexStageOutput<float> processVertices<float>(const Mesh&, const Material&, const Frame&,
                                                         const InstanceMatrices&);

} // namespace shadelab::ref
