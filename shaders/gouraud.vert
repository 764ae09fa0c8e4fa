// Gouraud shading, vertex stage: the lecture's lighting model evaluated once per vertex, at
// the vertex's eye-space position with its eye-space normal. The colour is interpolated.

in vec3 aVertexPosition;
in vec3 aVertexNormal;

uniform mat4 uMVMatrix;
uniform mat4 uPMatrix;
uniform mat3 uNMatrix;

out vec3 vLightWeighting;

#include "lighting.glsl"
#include "interpolation.vert.glsl"
#include "attributes.vert.glsl"

void main() {
    vec4 vertexPositionEye4 = uMVMatrix * vec4(aVertexPosition, 1.0);
    vec3 vertexPositionEye3 = vertexPositionEye4.xyz / vertexPositionEye4.w;
#ifdef NORMALS_AS_GIVEN
    // A subdivided mesh's normal is Phong's interpolated one already (not of unit length):
    // used as it is, Gouraud at the new vertex lights what Phong lights there.
    vec3 vertexNormalEye = uNMatrix * aVertexNormal;
#else
    vec3 vertexNormalEye = normalize(uNMatrix * aVertexNormal);
#endif

    vLightWeighting = phongLightWeighting(vertexPositionEye3, vertexNormalEye);

    gl_Position = uPMatrix * uMVMatrix * vec4(aVertexPosition, 1.0);
    SCREEN_SPACE_VARYING(vLightWeighting);
    passSurfaceAttributes();
}
