// sampleTexelColor(): the surface colour the lecture calls texelColor, baseColorFactor x
// baseColorTexture x COLOR_0, each factor present only where the scene has it (HAS_TEXTURE,
// HAS_VERTEX_COLOR).
// glTF's alphaMode decides the alpha: OPAQUE ignores it (alpha 1), MASK keeps a fragment
// whose alpha reaches the cutoff (then opaque) and discards the rest, BLEND keeps it.

uniform vec4 uBaseColorFactor;
#ifdef HAS_TEXTURE
uniform sampler2D uSampler;
in vec2 vTextureCoordinates;
#endif
#ifdef HAS_VERTEX_COLOR
in vec4 vVertexColor;
#endif
#ifdef ALPHA_MODE_MASK
uniform float uAlphaCutoff;
#endif

vec4 sampleTexelColor() {
    vec4 color = uBaseColorFactor;
#ifdef HAS_TEXTURE
    color *= texture(uSampler, INTERPOLATED(vTextureCoordinates));
#endif
#ifdef HAS_VERTEX_COLOR
    color *= INTERPOLATED(vVertexColor);
#endif
#if defined(ALPHA_MODE_OPAQUE)
    color.a = 1.0;
#elif defined(ALPHA_MODE_MASK)
    if (color.a < uAlphaCutoff) discard;
    color.a = 1.0;
#endif
    return color;
}
