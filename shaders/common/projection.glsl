// Non-planar projections: the GLSL mirror of src/scene/Projection.h (conventions there), set
// per draw for the camera drawing (render/core/CameraProjection.h). u_projection 0 is planar:
// the projection matrix decides and nothing here is used.
// Eye frame: +x right, +y up, -z forward. Window coordinates: gl_FragCoord's (y up).
uniform int u_projection;      // 0 planar, 1 angular fisheye, 2 equirectangular
uniform vec4 u_projViewport;   // x, y, width, height of the viewport (pixels)
uniform float u_projHalfFov;   // fisheye: half the field of view (rad)
uniform float u_projTilt;      // fisheye: tilt of the dome's zenith from forward toward up (rad)
uniform float u_projOdsOffset; // equirectangular: an ODS eye's circle radius, > 0 right, 0 none (pc)

const float kProjPi = 3.14159265358979;

// The dome's zenith and the image's up at the centre, in the eye frame; right is +x.
vec3 projDomeZenith() { return vec3(0.0, sin(u_projTilt), -cos(u_projTilt)); }
vec3 projDomeUp() { return vec3(0.0, cos(u_projTilt), sin(u_projTilt)); }

// The unit eye-frame ray through window point `window`; false outside the fisheye's circle.
bool projectionEyeRay(vec2 window, out vec3 dir)
{
    vec2 q = window - u_projViewport.xy;
    if (u_projection == 1) {
        float radius = 0.5 * min(u_projViewport.z, u_projViewport.w);
        vec2 s = (q - 0.5 * u_projViewport.zw) / radius;
        float rho = length(s);
        dir = projDomeZenith();
        if (rho > 1.0) return false;
        float theta = rho * u_projHalfFov;
        if (rho > 0.0)
            dir = cos(theta) * dir + (sin(theta) / rho) * (s.x * vec3(1.0, 0.0, 0.0) + s.y * projDomeUp());
        return true;
    }
    vec2 s = q / u_projViewport.zw;
    float lon = (s.x - 0.5) * 2.0 * kProjPi;
    float lat = (s.y - 0.5) * kProjPi;
    dir = vec3(cos(lat) * sin(lon), sin(lat), -cos(lat) * cos(lon));
    return true;
}

// Where the ray through window point `window` starts, in the eye frame (pc): the camera, or
// for an ODS eye the point of its circle the column's ray is tangent at.
vec3 projectionEyeRayOrigin(vec2 window)
{
    if (u_projection != 2 || u_projOdsOffset == 0.0) return vec3(0.0);
    float lon = ((window.x - u_projViewport.x) / u_projViewport.z - 0.5) * 2.0 * kProjPi;
    return u_projOdsOffset * vec3(cos(lon), 0.0, sin(lon));
}

// The ray of window point `window` in a caster's texture space (texFromEyeDir: the linear part
// of its texture-from-eye matrix, so it carries offsets in pc as well as directions): where it
// starts (the camera, or an ODS eye's point on its circle) and a point further along it; false
// outside the fisheye's circle.
bool projectionTextureRay(vec2 window, vec3 cameraTex, mat3 texFromEyeDir, out vec3 originTex,
                          out vec3 pointTex)
{
    vec3 eyeDir;
    if (!projectionEyeRay(window, eyeDir)) return false;
    originTex = cameraTex + texFromEyeDir * projectionEyeRayOrigin(window);
    pointTex = originTex + texFromEyeDir * eyeDir;
    return true;
}

// The window point where eye-frame position `eye` (pc; a direction where no ODS eye is drawn)
// lands; false outside the fisheye's field of view or inside an ODS eye's blind cylinder.
bool projectionWindowOf(vec3 eye, out vec2 window)
{
    vec3 d = normalize(eye);
    vec2 q;
    if (u_projection == 2 && u_projOdsOffset != 0.0) {
        // The column whose tangent ray passes through the point: rho sin(lonPoint - lon) = r.
        float rho = length(eye.xz);
        if (rho <= abs(u_projOdsOffset)) return false;
        float lon = atan(eye.x, -eye.z) - asin(u_projOdsOffset / rho);
        lon = mod(lon + kProjPi, 2.0 * kProjPi) - kProjPi;
        float lat = atan(eye.y, sqrt(rho * rho - u_projOdsOffset * u_projOdsOffset));
        q = vec2(lon / (2.0 * kProjPi) + 0.5, lat / kProjPi + 0.5) * u_projViewport.zw;
    } else if (u_projection == 1) {
        float a = d.x, b = dot(d, projDomeUp()), c = dot(d, projDomeZenith());
        float sinTheta = length(vec2(a, b));
        float theta = atan(sinTheta, c);
        if (theta > u_projHalfFov) return false;
        float radius = 0.5 * min(u_projViewport.z, u_projViewport.w);
        vec2 s = sinTheta > 0.0 ? (theta / u_projHalfFov) * vec2(a, b) / sinTheta : vec2(0.0);
        q = 0.5 * u_projViewport.zw + s * radius;
    } else {
        float lon = atan(d.x, -d.z);
        float lat = asin(clamp(d.y, -1.0, 1.0));
        q = vec2(lon / (2.0 * kProjPi) + 0.5, lat / kProjPi + 0.5) * u_projViewport.zw;
    }
    window = u_projViewport.xy + q;
    return true;
}

// A pixel's solid angle at window point `window` relative to the one at the fisheye's centre
// (the equator for equirectangular): what keeps a star's flux, sum of radiance times solid
// angle, independent of where it lands (Projection.h pixelsPerRadian).
float projectionPixelSolidAngleRatio(vec2 window)
{
    vec2 q = window - u_projViewport.xy;
    if (u_projection == 1) {
        float radius = 0.5 * min(u_projViewport.z, u_projViewport.w);
        float theta = length((q - 0.5 * u_projViewport.zw) / radius) * u_projHalfFov;
        return theta > 1e-4 ? sin(theta) / theta : 1.0;
    }
    float lat = (q.y / u_projViewport.w - 0.5) * kProjPi;
    return max(cos(lat), 1e-6);
}
