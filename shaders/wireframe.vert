// The viewer's wireframe overlay (W): every triangle edge once, as a GL line, over the shaded
// surface. GLES has no glPolygonMode, and glPolygonOffset does not apply to lines, so the line
// is pulled towards the eye instead: scaling an eye-space point about the eye keeps it on the
// same pixel (same x/z and y/z) and makes it a little nearer, enough to win the depth test
// against the surface the edge lies on, far too little to show edges behind the surface.

in vec3 aVertexPosition;

uniform mat4 uMVMatrix;
uniform mat4 uPMatrix;

void main() {
    vec4 vertexPositionEye4 = uMVMatrix * vec4(aVertexPosition, 1.0);
    vertexPositionEye4.xyz *= 0.998;
    gl_Position = uPMatrix * vertexPositionEye4;
}
