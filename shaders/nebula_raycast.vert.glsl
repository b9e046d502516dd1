#version 330 compatibility
// The volume's bounding cube, drawn with front faces culled: its back faces cover every pixel
// the volume can touch, also when the camera is inside it.
// Under a non-planar projection (u_projection != 0, shaders/common/projection.glsl) the drawable
// draws a triangle covering the viewport instead (gl_Vertex.xy in NDC) and the fragment shader
// takes each pixel's ray from the projection.
out vec3 v_texPos;  // position on the cube in texture space [0,1]^3
uniform int u_projection;

void main()
{
    v_texPos = gl_Vertex.xyz;
    if (u_projection != 0)
        gl_Position = vec4(gl_Vertex.xy, 0.0, 1.0);
    else
        gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
}
