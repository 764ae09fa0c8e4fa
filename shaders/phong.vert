// Phong shading, vertex stage: the lecture's vertex shader. It only transforms; the lighting
// model runs per fragment in phong.frag.

in vec3 aVertexPosition;
in vec3 aVertexNormal;

uniform mat4 uMVMatrix;
uniform mat4 uPMatrix;
uniform mat3 uNMatrix;

out vec3 vNormalEye;
out vec3 vPositionEye3;

#include "interpolation.vert.glsl"
#include "attributes.vert.glsl"

void main() {
    // Get vertex position in eye coordinates and send to the fragment shader. Notice that
    // vertexPositionEye4 is different from gl_Position.
    vec4 vertexPositionEye4 = uMVMatrix * vec4(aVertexPosition, 1.0);
    vPositionEye3 = vertexPositionEye4.xyz / vertexPositionEye4.w;

    // Transform the vertex normal to eye coordinates and send to fragment shader
#ifdef NORMALS_AS_GIVEN
    vNormalEye = uNMatrix * aVertexNormal; // a subdivided mesh's: interpolated already
#else
    vNormalEye = normalize(uNMatrix * aVertexNormal);
#endif

    // Transform the geometry
    gl_Position = uPMatrix * uMVMatrix * vec4(aVertexPosition, 1.0);

    SCREEN_SPACE_VARYING(vPositionEye3);
    SCREEN_SPACE_VARYING(vNormalEye);
    passSurfaceAttributes();
}
