//! Meshes: unit normals, seamless neighbours, crack-free LOD with skirts, windings, flat
//! shading, and each colour mode on a small constructed world.

use landform::mesh::{
    build_mesh, ColorMode, HeightBands, Mesh, MeshOptions, Shading, Winding, BAND_COLOURS,
    UNDECIDED_GREY,
};
use landform::{Region, WorldGrid};

use crate::util::default_world as world;

fn world_positions(mesh: &Mesh) -> Vec<[f64; 3]> {
    let o = mesh.origin();
    mesh.vertices()
        .iter()
        .map(|v| [0, 1, 2].map(|k| o[k] + f64::from(v.position[k])))
        .collect()
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[test]
fn normals_are_unit_length_and_the_grid_is_complete() {
    let region = Region::new([300.0, -700.0], 8.0, 65, 33).expect("valid region");
    for shading in [Shading::Smooth, Shading::Flat] {
        for skirts in [false, true] {
            let options = MeshOptions {
                shading,
                skirts,
                ..Default::default()
            };
            let mesh = world().mesh(&region, &options).unwrap();
            for v in mesh.vertices() {
                let len = dot(v.normal, v.normal).sqrt();
                assert!((len - 1.0).abs() < 1e-5, "normal length {len}");
                assert!((0.0..=1.0).contains(&v.uv[0]) && (0.0..=1.0).contains(&v.uv[1]));
            }
            assert!(mesh
                .indices()
                .iter()
                .all(|&i| (i as usize) < mesh.vertices().len()));
            let quads = 64 * 32;
            let skirt_tris = if skirts { 2 * (64 + 64 + 32 + 32) } else { 0 };
            assert_eq!(mesh.indices().len() / 3, 2 * quads + skirt_tris);
        }
    }
}

#[test]
fn ccw_faces_point_up_and_cw_faces_point_down() {
    let region = Region::new([0.0, 0.0], 4.0, 17, 17).expect("valid region");
    for (winding, sign) in [(Winding::Ccw, 1.0), (Winding::Cw, -1.0)] {
        let mesh = world()
            .mesh(
                &region,
                &MeshOptions {
                    winding,
                    ..Default::default()
                },
            )
            .unwrap();
        for t in mesh.indices().chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|k| mesh.vertices()[t[k] as usize]);
            let n = cross(sub(b.position, a.position), sub(c.position, a.position));
            assert!(n[1] * sign > 0.0, "{winding:?}: face normal {n:?}");
            assert!(dot(n, a.normal) * sign > 0.0);
        }
    }
}

#[test]
fn flat_shading_gives_each_face_its_own_normal() {
    let region = Region::new([0.0, 0.0], 4.0, 9, 9).expect("valid region");
    let mesh = world()
        .mesh(
            &region,
            &MeshOptions {
                shading: Shading::Flat,
                ..Default::default()
            },
        )
        .unwrap();
    assert_eq!(mesh.vertices().len(), 8 * 8 * 6);
    for t in mesh.indices().chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| mesh.vertices()[t[k] as usize]);
        assert_eq!(a.normal, b.normal);
        assert_eq!(a.normal, c.normal);
        let n = cross(sub(b.position, a.position), sub(c.position, a.position));
        let len = dot(n, n).sqrt();
        assert!((dot(n, a.normal) / len - 1.0).abs() < 1e-4);
    }
}

#[test]
fn adjacent_regions_share_positions_and_normals_along_their_edge() {
    let w = world();
    let cell = 4.0;
    let a = Region::new([1000.0, 2000.0], cell, 33, 33).expect("valid region");
    let b = Region::new([1000.0 + 32.0 * cell, 2000.0], cell, 33, 33).expect("valid region");
    let below = Region::new([1000.0, 2000.0 + 32.0 * cell], cell, 33, 33).expect("valid region");
    let options = MeshOptions::default();
    let (ma, mb, mc) = (
        w.mesh(&a, &options).unwrap(),
        w.mesh(&b, &options).unwrap(),
        w.mesh(&below, &options).unwrap(),
    );
    let (pa, pb, pc) = (
        world_positions(&ma),
        world_positions(&mb),
        world_positions(&mc),
    );
    for r in 0..33 {
        let (ia, ib) = (r * 33 + 32, r * 33);
        assert_eq!(pa[ia], pb[ib], "east edge row {r}");
        assert_eq!(
            ma.vertices()[ia].normal,
            mb.vertices()[ib].normal,
            "normal, row {r}"
        );
    }
    for c in 0..33 {
        let (ia, ic) = (32 * 33 + c, c);
        assert_eq!(pa[ia], pc[ic], "south edge column {c}");
        assert_eq!(ma.vertices()[ia].normal, mc.vertices()[ic].normal);
    }
}

/// Along an edge shared by a fine (lod 0) and a coarse (lod 2) mesh, every fine vertex is
/// either on the coarse edge's polyline or inside the vertical strip the skirts cover: the fine
/// skirt hangs below the fine edge, the coarse skirt below the coarse edge.
#[test]
fn skirts_cover_the_gap_between_levels_of_detail() {
    let w = world();
    let cell = 8.0;
    let fine = Region::new([-3000.0, 500.0], cell, 65, 65).expect("valid region");
    let coarse = Region::new([-3000.0 + 64.0 * cell, 500.0], cell, 65, 65).expect("valid region");
    let opts = |lod| MeshOptions {
        lod,
        skirts: true,
        ..Default::default()
    };
    let (mf, mc) = (
        w.mesh(&fine, &opts(0)).unwrap(),
        w.mesh(&coarse, &opts(2)).unwrap(),
    );
    let (pf, pc) = (world_positions(&mf), world_positions(&mc));
    let coarse_cols = 17;
    let mut worst_gap = 0.0f64;
    for r in 0..65 {
        let fine_y = pf[r * 65 + 64][1];
        // The coarse edge's polyline at this row: between coarse rows r/4 and r/4 + 1.
        let (k, t) = ((r / 4).min(15), (r % 4) as f64 / 4.0);
        let (k, t) = if r == 64 { (15, 1.0) } else { (k, t) };
        let y0 = pc[k * coarse_cols][1];
        let y1 = pc[(k + 1) * coarse_cols][1];
        let line = y0 + (y1 - y0) * t;
        let gap = fine_y - line;
        worst_gap = worst_gap.max(gap.abs());
        if gap > 0.0 {
            assert!(
                gap <= f64::from(mf.skirt_depth()),
                "row {r}: fine {gap} m above, skirt {}",
                mf.skirt_depth()
            );
        } else {
            assert!(
                -gap <= f64::from(mc.skirt_depth()),
                "row {r}: fine {} m below, skirt {}",
                -gap,
                mc.skirt_depth()
            );
        }
        if r % 4 == 0 {
            assert_eq!(gap, 0.0, "coarse vertices are fine vertices");
        }
    }
    assert!(worst_gap > 0.0, "the test must see a real gap");
}

#[test]
fn lod_needs_cells_divisible_by_its_stride() {
    let region = Region::new([0.0, 0.0], 4.0, 32, 33).expect("valid region");
    assert!(world()
        .mesh(
            &region,
            &MeshOptions {
                lod: 1,
                ..Default::default()
            }
        )
        .is_err());
}

/// A constructed 5x3 world (plus apron): two biomes, red and blue, blending from left to right,
/// heights stepping through the bands, flat except one steep column.
fn constructed() -> (WorldGrid, [[u8; 3]; 2]) {
    let inner_w = [1.0f32, 0.9, 0.5, 0.2, 0.0];
    let heights_by_col = [0.0f32, 8.0, 50.0, 200.0, 400.0];
    let (aw, ah) = (7, 5);
    let mut heights = vec![0.0; aw * ah];
    let mut red = vec![0.0; aw * ah];
    for r in 0..ah {
        for c in 0..aw {
            let ic = c.saturating_sub(1).min(4);
            heights[r * aw + c] = heights_by_col[ic];
            red[r * aw + c] = inner_w[ic];
        }
    }
    let blue = red.iter().map(|w| 1.0 - w).collect();
    let grid = WorldGrid::new(
        Region::new([0.0, 0.0], 1000.0, aw, ah).expect("valid region"),
        heights,
        vec![red, blue],
        std::array::from_fn(|_| vec![0.5; aw * ah]),
    )
    .expect("planes match the region");
    (grid, [[255, 0, 0], [0, 0, 255]])
}

fn colours(mode: ColorMode) -> Vec<[u8; 3]> {
    let (grid, biomes) = constructed();
    let options = MeshOptions {
        color_mode: mode,
        ..Default::default()
    };
    let mesh = build_mesh(&grid, &biomes, &options).unwrap();
    // The middle row's five vertices.
    (0..5)
        .map(|c| {
            let v = mesh.vertices()[5 + c].color;
            [v[0], v[1], v[2]]
        })
        .collect()
}

#[test]
fn each_colour_mode_shows_what_its_figure_describes() {
    let bands = HeightBands::default();
    assert!(bands.water > 0.0 && 8.0 < bands.sand && 50.0 < bands.grass && 200.0 < bands.rock);
    assert_eq!(colours(ColorMode::HeightBands), BAND_COLOURS.to_vec());

    let dominant = colours(ColorMode::DominantBiome);
    assert_eq!(
        dominant,
        vec![
            [255, 0, 0],
            [255, 0, 0],
            [255, 0, 0],
            [0, 0, 255],
            [0, 0, 255]
        ]
    );

    let blend = colours(ColorMode::BiomeBlend);
    assert_eq!(blend[0], [255, 0, 0]);
    assert_eq!(blend[2], [128, 0, 128]);
    assert_eq!(blend[4], [0, 0, 255]);

    let over75 = colours(ColorMode::Dominant75);
    assert_eq!(
        over75,
        vec![
            [255, 0, 0],
            [255, 0, 0],
            UNDECIDED_GREY,
            [0, 0, 255],
            [0, 0, 255]
        ]
    );

    let purity = colours(ColorMode::Purity);
    assert_eq!(purity[0], [255, 255, 255]);
    assert_eq!(purity[2], [0, 0, 0]);
    assert!(purity[1][0] > purity[2][0] && purity[1][0] < 255);

    let zones = colours(ColorMode::BlendZones);
    assert_ne!(zones[0], zones[2], "pure and blended ground differ");
    assert!(
        zones[2][1] < zones[2][0] && zones[2][2] > 100,
        "blend zone is highlighted: {:?}",
        zones[2]
    );
    assert!(
        zones[0][0] < 255 && zones[0][1] == 0,
        "pure ground is its dimmed biome colour: {:?}",
        zones[0]
    );

    let slope = colours(ColorMode::Slope);
    // Column 0 is the foot of an 8 m rise over 2 km (central differences): nearly flat.
    assert!(
        slope[0][0] <= 2 && slope[0][0] == slope[0][1],
        "flat ground is black: {:?}",
        slope[0]
    );
    // Columns 1 to 4 sit on steps 1000 m wide: gentle, but steeper towards the peak.
    assert!(slope[3][0] > slope[1][0]);
}

#[test]
fn grown_region_adds_one_sample_each_side() {
    let r = Region::new([10.0, 20.0], 2.0, 5, 4).expect("valid region");
    let a = r.grown(1).expect("inside the range");
    assert_eq!((a.origin(), a.width(), a.height()), ([8.0, 18.0], 7, 6));
}

/// Every mode, shading, winding and level of detail (skirts at one) of one default-world
/// region hashed to the bytes they had before the vertex rows were rewritten (normals a row at
/// a time, huge pages under the vectors): a speed-up must not change a vertex.
#[test]
fn meshes_keep_their_bytes() {
    let w = world();
    let region = Region::new([3.0, -7.0], w.config().cell, 257, 129).unwrap();
    let grid = w.generate(&region.grown(1).unwrap());
    let colours: Vec<[u8; 3]> = w.config().biomes.iter().map(|b| b.color).collect();
    let modes = [
        "biome-blend",
        "height-bands",
        "dominant-biome",
        "blend-zones",
        "dominant-75",
        "purity",
        "slope",
    ];
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut eat = |v: u64| h = (h ^ v).wrapping_mul(0x0100_0000_01b3);
    for lod in [0u32, 1, 3] {
        for mode in modes {
            for shading in [Shading::Smooth, Shading::Flat] {
                let options = MeshOptions {
                    lod,
                    color_mode: mode.parse::<ColorMode>().unwrap(),
                    shading,
                    skirts: lod == 1,
                    winding: if lod == 3 { Winding::Cw } else { Winding::Ccw },
                    ..MeshOptions::default()
                };
                let m = build_mesh(&grid, &colours, &options).unwrap();
                for v in m.vertices() {
                    for f in v.position.iter().chain(&v.normal).chain(&v.uv) {
                        eat(u64::from(f.to_bits()));
                    }
                    for c in v.color {
                        eat(u64::from(c));
                    }
                }
                for &i in m.indices() {
                    eat(u64::from(i));
                }
            }
        }
    }
    // Changed from 0xfbba_df02_59b4_2dc5 when the default preset's mountains became an uplift
    // biome (issue 34), and from 0x8659_4d39_7807_d322 when the uplift's smoothing left the
    // channels alone (issue 34).
    assert_eq!(h, 0x1738_e18b_19f8_2fe7, "mesh bytes changed: {h:016x}");
}
