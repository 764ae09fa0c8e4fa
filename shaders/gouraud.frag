// Gouraud shading, fragment stage: the interpolated light weighting times the texel colour,
// which is still sampled per fragment.

precision FRAGMENT_PRECISION float; // the lecture: mediump; shadelab's default: highp

in vec3 vLightWeighting;

out vec4 fragColor;

#include "interpolation.frag.glsl"
#include "surface.glsl"

void main() {
    vec4 texelColor = sampleTexelColor();
    fragColor = vec4(INTERPOLATED(vLightWeighting) * texelColor.rgb, texelColor.a);
}
