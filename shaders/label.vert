// The viewer's labels: a rectangle of text (rasterised by the chart library) filling the
// viewport it is drawn in. No vertex attributes: the four corners come from gl_VertexID, drawn
// as a triangle strip. The texture's rows run top to bottom, GL's window y upwards.

out vec2 vTextureCoord;

void main() {
    vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1));
    vTextureCoord = vec2(corner.x, 1.0 - corner.y);
    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
