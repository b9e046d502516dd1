// The ray set-up both single-pass casters share (nebula_raycast, nebula_reflection): the ray
// from the camera through this fragment, its span in the unit cube, and the range of segments
// that can touch the data's occupied sphere. Needs common/ray_box.glsl and common/jitter.glsl.
//
// Empty-space skipping that changes no sample: segments wholly before the occupied sphere and
// those starting after it would add exactly nothing, so the loop runs over the segments between,
// on the same grid a_k = tEnter + k D as without skipping.
struct RaySegments {
    vec3 origin;       // where the ray starts (the eye; behind the cube for a parallel ray)
    vec3 dir;          // unit, texture space
    vec2 span;         // (tEnter, tExit) in the cube
    int firstSegment;  // first k whose segment can touch the occupied sphere
    float stop;        // segments starting at or after this add nothing
    float jitter;      // offset of the sample within each segment, [0, 1)
};

// False when the ray misses the cube or the occupied sphere (the fragment adds nothing).
// orthoDirTex: the view direction of an orthographic camera (0 for a perspective one): the
// ray is parallel to it through this fragment, starting 4 cube edges behind the back face
// (outside the cube, whose diagonal is 1.73), so the segment grid and the jitter work as for
// an eye outside it.
bool beginRay(vec3 cameraTex, vec3 orthoDirTex, vec3 texPos, float stepLength,
              float occupiedRadius, bool jitterEnabled, uint jitterSeed, out RaySegments ray)
{
    bool parallel = dot(orthoDirTex, orthoDirTex) > 0.0;
    ray.dir = parallel ? orthoDirTex : normalize(texPos - cameraTex);
    ray.origin = parallel ? texPos - 4.0 * orthoDirTex : cameraTex;
    ray.span = intersectUnitBox(ray.origin, ray.dir);
    if (ray.span.y <= ray.span.x) return false;
    vec2 occupied = intersectCentredSphere(ray.origin, ray.dir, occupiedRadius);
    if (occupied.y <= max(occupied.x, ray.span.x)) return false;
    ray.firstSegment = max(0, int(floor((occupied.x - ray.span.x) / stepLength)) - 1);
    ray.stop = min(ray.span.y, occupied.y);
    ray.jitter = jitterEnabled ? pixelJitter(uvec2(gl_FragCoord.xy), jitterSeed) : 0.5;
    return true;
}
