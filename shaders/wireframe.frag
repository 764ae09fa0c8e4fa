// The viewer's wireframe overlay: one colour for every edge.
precision FRAGMENT_PRECISION float;

uniform vec4 uWireColor;

out vec4 fragColor;

void main() {
    fragColor = uWireColor;
}
