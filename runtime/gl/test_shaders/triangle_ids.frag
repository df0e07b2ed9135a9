// Writes which triangle covered the pixel and a tag: integer outputs prove that integer
// attachments read back exactly and in the right row order.
layout(location = 0) out int out_primitive;  // GL_R32I attachment
layout(location = 1) out uint out_tag;       // GL_R8UI attachment
layout(location = 2) out vec4 out_color;     // GL_RGBA8 attachment

uniform uint u_tag;

void main() {
    out_primitive = gl_PrimitiveID;
    out_tag = tag_value(u_tag);
    out_color = vec4(1.0, 0.5, 0.0, 1.0);
}
