#pragma once
// GLM with OpenGL conventions: right-handed eye space looking down -Z, clip-space depth in
// [-1, 1], column-major matrices, column vectors (clip = clipFromEye * eyeFromWorld * world).
// Transforms are named destination-from-source (eyeFromWorld), as pbrt does, and composed in
// double on the CPU; only the finished matrices are cast to float for GL.
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace shadelab {

using glm::dmat3;
using glm::dmat4;
using glm::dvec2;
using glm::dvec3;
using glm::dvec4;
using glm::mat3;
using glm::mat4;
using glm::vec2;
using glm::vec3;
using glm::vec4;

// The normal matrix of the lecture's uNMatrix: the inverse transpose of the upper-left 3x3 of
// the model-view matrix, so normals stay perpendicular to surfaces under non-uniform scale.
inline dmat3 normalMatrix(const dmat4& eyeFromModel) {
    return glm::transpose(glm::inverse(dmat3(eyeFromModel)));
}

} // namespace shadelab
