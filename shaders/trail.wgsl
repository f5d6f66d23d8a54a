// The contact-point trail: one instance per segment between ring-buffer slots i and
// i + 1 (bound twice at a one-point offset), expanded to a quad in pixels and shaded
// as an anti-aliased capsule that fades with age.

struct TrailStyle {
    color: vec4<f32>,
    // (width px, -, -, -)
    params: vec4<f32>,
};

@group(0) @binding(1) var<uniform> style: TrailStyle;

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) px: vec2<f32>,
    @location(1) a: vec2<f32>,
    @location(2) b: vec2<f32>,
    @location(3) alpha: f32,
};

@vertex
fn vs_main(@builtin(vertex_index) vi: u32, @location(0) p0: vec4<f32>, @location(1) p1: vec4<f32>) -> VsOut {
    let c = quad_corner(vi);
    let a = world_to_px(p0.xy);
    let b = world_to_px(p1.xy);
    let half = 0.5 * style.params.x + 1.5;
    var dir = b - a;
    let len = length(dir);
    if (len > 1e-6) {
        dir = dir / len;
    } else {
        dir = vec2<f32>(1.0, 0.0);
    }
    let n = vec2<f32>(-dir.y, dir.x);
    // Along the segment from a - half to b + half, across by +-half.
    let along = mix(-half, len + half, c.x * 0.5 + 0.5);
    let px = a + dir * along + n * (c.y * half);
    let age = max(cam.t_now - 0.5 * (p0.z + p1.z), 0.0);
    var out: VsOut;
    out.clip = px_to_clip(px);
    out.px = px;
    out.a = a;
    out.b = b;
    out.alpha = clamp(1.0 - age / max(cam.fade, 1e-6), 0.08, 1.0);
    return out;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    let d = segment_distance(in.px, in.a, in.b);
    let cover = clamp(0.5 * style.params.x + 0.5 - d, 0.0, 1.0);
    let a = style.color.a * in.alpha * cover;
    return vec4<f32>(style.color.rgb * a, a);
}
