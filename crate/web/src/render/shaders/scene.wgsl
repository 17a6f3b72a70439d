// PUMA Lab's scene shader: lit instanced solids and coloured lines, sharing one uniform block.
// Colours arrive linear. On an sRGB target (WebGL2) the hardware encodes them; otherwise (WebGPU's canvas)
// `output` does, when globals.eye.w is 1.

struct Globals {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,        // camera position in the base frame [m]; w = 1: encode sRGB here
    light: vec4<f32>,      // direction towards the key light (unit)
};

@group(0) @binding(0) var<uniform> globals: Globals;

struct SolidIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    // base_from_solid, scale included, as four columns
    @location(2) m0: vec4<f32>,
    @location(3) m1: vec4<f32>,
    @location(4) m2: vec4<f32>,
    @location(5) m3: vec4<f32>,
    // the inverse transpose of its 3×3 part, for normals, as three columns
    @location(6) n0: vec4<f32>,
    @location(7) n1: vec4<f32>,
    @location(8) n2: vec4<f32>,
    @location(9) color: vec4<f32>,
};

struct SolidOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

fn srgb(c: vec3<f32>) -> vec3<f32> {
    let low = c * 12.92;
    let high = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - vec3<f32>(0.055);
    return select(high, low, c <= vec3<f32>(0.0031308));
}

fn output(rgb: vec3<f32>, a: f32) -> vec4<f32> {
    let c = clamp(rgb, vec3<f32>(0.0), vec3<f32>(1.0));
    if globals.eye.w > 0.5 {
        return vec4<f32>(srgb(c), a);
    }
    return vec4<f32>(c, a);
}

@vertex
fn vs_solid(in: SolidIn) -> SolidOut {
    let base_from_solid = mat4x4<f32>(in.m0, in.m1, in.m2, in.m3);
    let normal_matrix = mat3x3<f32>(in.n0.xyz, in.n1.xyz, in.n2.xyz);
    let world = base_from_solid * vec4<f32>(in.position, 1.0);
    var out: SolidOut;
    out.clip = globals.view_proj * world;
    out.world = world.xyz;
    out.normal = normal_matrix * in.normal;
    out.color = in.color;
    return out;
}

@fragment
fn fs_solid(in: SolidOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    let l = globals.light.xyz;
    let v = normalize(globals.eye.xyz - in.world);
    let h = normalize(l + v);
    // Key light, a dimmer fill from the opposite side, and a sky/ground hemisphere ambient.
    let key = max(dot(n, l), 0.0);
    let fill = 0.35 * max(dot(n, -vec3<f32>(l.x, l.y, 0.0)), 0.0);
    let ambient = mix(0.18, 0.32, 0.5 + 0.5 * n.z);
    let specular = 0.28 * pow(max(dot(n, h), 0.0), 48.0);
    let rgb = in.color.rgb * (ambient + 0.75 * key + fill) + vec3<f32>(specular);
    return output(rgb, in.color.a);
}

struct LineIn {
    @location(0) position: vec3<f32>,
    @location(1) color: vec4<f32>,
};

struct LineOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_line(in: LineIn) -> LineOut {
    var out: LineOut;
    out.clip = globals.view_proj * vec4<f32>(in.position, 1.0);
    out.color = in.color;
    return out;
}

@fragment
fn fs_line(in: LineOut) -> @location(0) vec4<f32> {
    return output(in.color.rgb, in.color.a);
}
