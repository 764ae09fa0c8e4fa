// The per-vertex inputs every mode passes through unchanged to the fragment shader's texel
// colour: texture coordinates and vertex colours, declared only where the scene has them.
// Call passSurfaceAttributes() after gl_Position is written.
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
    SCREEN_SPACE_VARYING(vTextureCoordinates);
#endif
#ifdef HAS_VERTEX_COLOR
    vVertexColor = aVertexColor;
    SCREEN_SPACE_VARYING(vVertexColor);
#endif
    SCREEN_SPACE_END();
}
