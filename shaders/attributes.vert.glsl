// The per-vertex inputs every mode passes through unchanged to the fragment shader's texel
// colour: texture coordinates and vertex colours, declared only where the scene has them.
#ifdef HAS_TEXTURE
in vec2 aTextureCoordinates;
out vec2 vTextureCoordinates;
#endif
#ifdef HAS_VERTEX_COLOR
in vec4 aVertexColor;
out vec4 vVertexColor;
#endif

void passSurfaceAttributes() {
#ifdef HAS_TEXTURE
    vTextureCoordinates = aTextureCoordinates;
#endif
#ifdef HAS_VERTEX_COLOR
    vVertexColor = aVertexColor;
#endif
}
