// The lecture's Phong lighting model, shared by the three shading modes. phongLightWeighting()
// returns the lecture's lightWeighting, the sum of the three reflection components:
//     uAmbientLightColor + sum over lights of
//         uDiffuseLightColor * max(N.L, 0) + uSpecularLightColor * max(R.V, 0)^shininess
// The caller multiplies it by the texel colour, which makes k_a = k_d = k_s = that colour,
// exactly as the lecture's fragment shader does. It runs in the vertex shader for flat and
// Gouraud shading and in the fragment shader for Phong shading; app/shading/lighting.h is the
// same function in C++.
//
// Where the lecture leaves a case open, shadelab does what the lecture's code does:
//  - the specular term is added even when N.L < 0 (light behind the surface); R.V can still
//    be positive there;
//  - pow(0.0, 0.0) is undefined in GLSL, so shininess 0 gives whatever the driver returns
//    where R.V = 0 (llvmpipe: 1.0);
//  - a zero-length N, L or V (light or eye on the surface) makes normalize() undefined;
//  - the normal passed in is used as given: Phong's interpolated vNormalEye is not
//    renormalised, as in the lecture.
// shadelab's generated #defines: NUM_LIGHTS (>= 1), HAS_SPOT_LIGHTS when a spot light is in
// the scene.

uniform vec3 uAmbientLightColor;
// Eye space. w = 1: a point light at xyz (the lecture's uLightPosition); w = 0: a directional
// light, xyz the direction towards it. One formula serves both: L = xyz - P * w.
uniform vec4 uLightPosition[NUM_LIGHTS];
uniform vec3 uDiffuseLightColor[NUM_LIGHTS];
uniform vec3 uSpecularLightColor[NUM_LIGHTS];
uniform float uShininess; // the lecture's `const float shininess = 32.0`, now a uniform
#ifdef HAS_SPOT_LIGHTS
// KHR_lights_punctual's cone: clamp(dot(spot direction, -L) * scale + offset, 0, 1)^2;
// scale 0 and offset 1 for lights that are not spots.
uniform vec3 uSpotDirection[NUM_LIGHTS];
uniform vec2 uSpotScaleOffset[NUM_LIGHTS];
#endif

vec3 phongLightWeighting(vec3 positionEye3, vec3 normalEye) {
    // Calculate viewVector (V) in eye coordinates as (0.0, 0.0, 0.0) - positionEye3
    vec3 viewVectorEye = -normalize(positionEye3);
    vec3 weighting = uAmbientLightColor;
    for (int i = 0; i < NUM_LIGHTS; ++i) {
        // Calculate the vector (L) to the light source
        vec3 vectorToLightSource =
            normalize(uLightPosition[i].xyz - positionEye3 * uLightPosition[i].w);
        // Calculate N dot L for diffuse lighting
        float diffuseLightWeighting = max(dot(normalEye, vectorToLightSource), 0.0);
        // Calculate the reflection vector (R) that is needed for specular light
        vec3 reflectionVector = normalize(reflect(-vectorToLightSource, normalEye));
        float rdotv = max(dot(reflectionVector, viewVectorEye), 0.0);
        float specularLightWeighting = pow(rdotv, uShininess);
        vec3 lightI = uDiffuseLightColor[i] * diffuseLightWeighting +
                      uSpecularLightColor[i] * specularLightWeighting;
#ifdef HAS_SPOT_LIGHTS
        float cone = clamp(dot(uSpotDirection[i], -vectorToLightSource) *
                               uSpotScaleOffset[i].x + uSpotScaleOffset[i].y, 0.0, 1.0);
        lightI *= cone * cone;
#endif
        weighting += lightI;
    }
    return weighting;
}
