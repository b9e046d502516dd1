// The ray set-up both single-pass casters share (nebula_raycast, nebula_reflection): the ray
// from the camera through this fragment, its span in the unit cube, and the range of segments
// that can touch the data's occupied sphere. Needs common/ray_box.glsl and common/jitter.glsl.
//
// Empty-space skipping that changes no sample: segments wholly before the occupied sphere and
// those starting after it would add exactly nothing, so the loop runs over the segments between,
// on the same grid a_k = tEnter + k D as without skipping.
struct RaySegments {
    vec3 dir;          // unit, texture space
    vec2 span;         // (tEnter, tExit) in the cube
    int firstSegment;  // first k whose segment can touch the occupied sphere
    float stop;        // segments starting at or after this add nothing
    float jitter;      // offset of the sample within each segment, [0, 1)
};

// False when the ray misses the cube or the occupied sphere (the fragment adds nothing).
bool beginRay(vec3 cameraTex, vec3 texPos, float stepLength, float occupiedRadius,
              bool jitterEnabled, uint jitterSeed, out RaySegments ray)
{
    ray.dir = normalize(texPos - cameraTex);
    ray.span = intersectUnitBox(cameraTex, ray.dir);
    if (ray.span.y <= ray.span.x) return false;
    vec2 occupied = intersectCentredSphere(cameraTex, ray.dir, occupiedRadius);
    if (occupied.y <= max(occupied.x, ray.span.x)) return false;
    ray.firstSegment = max(0, int(floor((occupied.x - ray.span.x) / stepLength)) - 1);
    ray.stop = min(ray.span.y, occupied.y);
    ray.jitter = jitterEnabled ? pixelJitter(uvec2(gl_FragCoord.xy), jitterSeed) : 0.5;
    return true;
}
