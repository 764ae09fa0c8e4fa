// The viewer's labels: the text's pixels as they were rasterised, one texel a pixel.
precision FRAGMENT_PRECISION float;

in vec2 vTextureCoord;

uniform sampler2D uLabel;

out vec4 fragColor;

void main() {
    fragColor = texture(uLabel, vTextureCoord);
}
