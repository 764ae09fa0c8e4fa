// Flat shading, vertex stage: the lecture's lighting model evaluated once per triangle, at
// the triangle's eye-space centroid with its face normal. GLES 3 has no geometry shader, so
// the host gives every triangle its own three vertices, each carrying the triangle's
// model-space centroid and face normal (normalize(cross(b - a, c - a)) in winding order);
// all three compute the same colour, passed on `flat`.

in vec3 aVertexPosition;
in vec3 aFaceCentroid;
in vec3 aFaceNormal;

uniform mat4 uMVMatrix;
uniform mat4 uPMatrix;
uniform mat3 uNMatrix;

flat out vec3 vLightWeighting;

#include "lighting.glsl"
#include "interpolation.vert.glsl"
#include "attributes.vert.glsl"

void main() {
    vec4 centroidEye4 = uMVMatrix * vec4(aFaceCentroid, 1.0);
    vec3 faceNormalEye = normalize(uNMatrix * aFaceNormal);

    vLightWeighting = phongLightWeighting(centroidEye4.xyz / centroidEye4.w, faceNormalEye);

    gl_Position = uPMatrix * uMVMatrix * vec4(aVertexPosition, 1.0);
    passSurfaceAttributes();
}
