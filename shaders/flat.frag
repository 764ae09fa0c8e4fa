// Flat shading, fragment stage: one light weighting for the whole triangle, times the texel
// colour, which is still sampled per fragment.

precision FRAGMENT_PRECISION float; // the lecture: mediump; shadelab's default: highp

flat in vec3 vLightWeighting;

out vec4 fragColor;

#include "interpolation.frag.glsl"
#include "surface.glsl"

void main() {
    vec4 texelColor = sampleTexelColor();
    fragColor = vec4(vLightWeighting * texelColor.rgb, texelColor.a);
}
