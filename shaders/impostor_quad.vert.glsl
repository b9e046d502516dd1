#version 330 compatibility
// An impostor's camera-facing square, centred on the local origin (the nebula's centre; the
// model-view is camera-relative, computed in double on the CPU). gl_Vertex.xy in [-1, 1]^2 are
// the corners. The square faces the current eye, and its up edge follows the up of the camera
// that took the images, so they keep the roll they were taken with.
#include "common/projection.glsl"

uniform vec3 u_captureUp;   // unit, in the local frame (world axes)
uniform float u_halfSize;   // half the edge, at the centre's distance

out vec2 v_uv;

void main()
{
    vec3 centre = (gl_ModelViewMatrix * vec4(0.0, 0.0, 0.0, 1.0)).xyz;
    vec3 forward = normalize(centre);
    vec3 up = normalize(mat3(gl_ModelViewMatrix) * u_captureUp);
    // As OSG's lookAt: right = forward x up, so texture s runs along right and t along up.
    vec3 right = normalize(cross(forward, up));
    up = cross(right, forward);
    vec3 p = centre + u_halfSize * (gl_Vertex.x * right + gl_Vertex.y * up);
    v_uv = gl_Vertex.xy * 0.5 + 0.5;
    vec2 window;
    if (u_projection == 0)
        gl_Position = gl_ProjectionMatrix * vec4(p, 1.0);
    else if (projectionWindowOf(p, window))
        gl_Position = vec4((window - u_projViewport.xy) / u_projViewport.zw * 2.0 - 1.0, 0.0, 1.0);
    else
        gl_Position = vec4(2.0, 2.0, 2.0, 1.0);  // outside the fisheye's field: not drawn
}
