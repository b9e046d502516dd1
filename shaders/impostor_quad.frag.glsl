#version 330 compatibility
// An impostor's images composited like the ray cast they stand for: dst = C + T dst per band
// (dual-source blending). In a cross-fade the full ray cast was drawn just before with its
// radiance scaled by 1 - w and its own transmittance; this adds w times the impostor's radiance
// and leaves the transmittance to it (ImpostorManager.h says why).
uniform sampler2D u_radiance;       // premultiplied radiance of the nebula alone
uniform sampler2D u_transmittance;  // per-band transmittance of the nebula alone
uniform float u_weight;             // w: 1 all impostor

in vec2 v_uv;

layout(location = 0, index = 0) out vec4 o_radiance;
layout(location = 0, index = 1) out vec4 o_transmittance;

void main()
{
    vec3 radiance = u_weight * texture(u_radiance, v_uv).rgb;
    vec3 transmittance = u_weight < 1.0 ? vec3(1.0) : texture(u_transmittance, v_uv).rgb;
    float meanTransmittance = dot(transmittance, vec3(1.0 / 3.0));
    o_radiance = vec4(radiance, 1.0 - meanTransmittance);
    o_transmittance = vec4(transmittance, meanTransmittance);
}
