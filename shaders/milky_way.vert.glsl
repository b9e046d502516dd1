#version 330 compatibility
// A quad covering the viewport (gl_Vertex.xy in NDC), drawn with no matrices. Carries the view
// ray to each pixel: the ICRS direction is affine in NDC for a pinhole camera, so it is computed
// exactly per fragment from three vectors set per draw in double precision (MilkyWayBackground).
out vec2 v_ndc;

void main()
{
    v_ndc = gl_Vertex.xy;
    // Depth 0, inside every near/far range; the pass neither tests nor writes depth.
    gl_Position = vec4(gl_Vertex.xy, 0.0, 1.0);
}
