// An ensemble's trails: one instance per kept point (x, y, t, colour value),
// expanded to a small anti-aliased disc in pixels, coloured on the viridis map
// by the member's value and fading with age like the sleigh's trail.

// Viridis at 0, 1/4, 1/2, 3/4 and 1 (matplotlib's stops), interpolated.
fn viridis(f: f32) -> vec3<f32> {
    var stops = array<vec3<f32>, 5>(
        vec3<f32>(0.267, 0.005, 0.329), vec3<f32>(0.231, 0.322, 0.545), vec3<f32>(0.129, 0.569, 0.549),
        vec3<f32>(0.369, 0.788, 0.384), vec3<f32>(0.993, 0.906, 0.144),
    );
    let x = clamp(f, 0.0, 1.0) * 4.0;
    let i = min(u32(floor(x)), 3u);
    return mix(stops[i], stops[i + 1u], x - f32(i));
}

const RADIUS_PX: f32 = 1.3;

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) offset: vec2<f32>,
    @location(1) color: vec4<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) vi: u32, @location(0) p: vec4<f32>) -> VsOut {
    let c = quad_corner(vi);
    let r = RADIUS_PX + 1.0;
    let age = max(cam.t_now - p.z, 0.0);
    var out: VsOut;
    out.clip = px_to_clip(world_to_px(p.xy) + c * r);
    out.offset = c * r;
    out.color = vec4<f32>(viridis(p.w), 0.55 * clamp(1.0 - age / max(cam.fade, 1e-6), 0.05, 1.0));
    return out;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    let a = in.color.a * clamp(RADIUS_PX + 0.5 - length(in.offset), 0.0, 1.0);
    return vec4<f32>(in.color.rgb * a, a);
}
