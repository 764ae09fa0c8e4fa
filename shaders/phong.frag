// Phong shading, fragment stage: the lecture's fragment shader. The interpolated eye-space
// normal and position reach every fragment, and the lighting model is evaluated here.

// The lecture declares mediump. shadelab defaults to highp (FRAGMENT_PRECISION) because
// llvmpipe really computes mediump in 16-bit floats; `--precision mediump` restores the
// lecture's declaration.
precision FRAGMENT_PRECISION float;

in vec3 vNormalEye;
in vec3 vPositionEye3;

out vec4 fragColor; // the lecture's gl_FragColor

#include "lighting.glsl"
#include "interpolation.frag.glsl"
#include "surface.glsl"

void main() {
    vec3 lightWeighting =
        phongLightWeighting(INTERPOLATED(vPositionEye3), fragmentNormal(INTERPOLATED(vNormalEye)));

    // Sample the texture, modulate texel color with lightweighting and write as final color
    vec4 texelColor = sampleTexelColor();
    fragColor = vec4(lightWeighting.rgb * texelColor.rgb, texelColor.a);
}
