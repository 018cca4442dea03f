//! Chunks and scatter: any order and thread count give the same bytes, neighbours share their
//! edges, instances keep their spacing across chunk borders and do not depend on how the world
//! was cut into chunks.

use landform::mesh::MeshOptions;
use landform::scatter::Instance;
use landform::seed::fnv1a64;
use landform::{Chunk, ChunkCoord, Region, World, WorldConfig};

fn world() -> World {
    let mut config = WorldConfig::preset("default").unwrap();
    config.chunk_size = 32;
    World::new(&config).unwrap()
}

fn chunk_bytes(c: &Chunk) -> Vec<u8> {
    let mut b = Vec::new();
    for v in c.grid.heights.iter().chain(c.grid.weights.iter().flatten()) {
        b.extend_from_slice(&v.to_le_bytes());
    }
    for v in c.mesh.vertices() {
        for f in v.position.iter().chain(&v.normal).chain(&v.uv) {
            b.extend_from_slice(&f.to_le_bytes());
        }
        b.extend_from_slice(&v.color);
    }
    for i in c.mesh.indices() {
        b.extend_from_slice(&i.to_le_bytes());
    }
    b
}

fn block(order: &[(i32, i32)], threads: usize) -> Vec<(ChunkCoord, u64)> {
    let w = world();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut out: Vec<(ChunkCoord, u64)> = pool.install(|| {
        order
            .iter()
            .map(|&(x, z)| {
                let c = w
                    .chunk(
                        ChunkCoord::new(x, z),
                        &MeshOptions {
                            lod: 1,
                            ..Default::default()
                        },
                    )
                    .unwrap();
                (c.coord, fnv1a64(&chunk_bytes(&c)))
            })
            .collect()
    });
    out.sort();
    out
}

#[test]
fn a_block_of_chunks_is_the_same_in_any_order_and_thread_count() {
    let forward: Vec<(i32, i32)> = (-1..=1)
        .flat_map(|z| (-1..=1).map(move |x| (x, z)))
        .collect();
    let mut scrambled = forward.clone();
    scrambled.reverse();
    scrambled.swap(1, 5);
    assert_eq!(block(&forward, 1), block(&scrambled, 2));
}

#[test]
fn neighbouring_chunks_share_their_edge_samples_and_normals() {
    let w = world();
    let n = w.chunk_size();
    let opts = MeshOptions::default();
    let a = w.chunk(ChunkCoord::new(-3, 7), &opts).unwrap();
    let east = w.chunk(ChunkCoord::new(-2, 7), &opts).unwrap();
    let south = w.chunk(ChunkCoord::new(-3, 8), &opts).unwrap();
    let s = n + 1;
    for k in 0..s {
        assert_eq!(
            a.grid.heights[k * s + n].to_bits(),
            east.grid.heights[k * s].to_bits()
        );
        assert_eq!(
            a.grid.heights[n * s + k].to_bits(),
            south.grid.heights[k].to_bits()
        );
        for b in 0..a.grid.weights.len() {
            assert_eq!(
                a.grid.weights[b][k * s + n].to_bits(),
                east.grid.weights[b][k * s].to_bits()
            );
        }
        assert_eq!(
            a.mesh.vertices()[k * s + n].normal,
            east.mesh.vertices()[k * s].normal
        );
        assert_eq!(
            a.mesh.vertices()[n * s + k].normal,
            south.mesh.vertices()[k].normal
        );
    }
}

#[test]
fn chunks_reassemble_into_one_grid_of_the_same_area() {
    let w = world();
    let n = w.chunk_size();
    let cell = w.config().cell;
    let big = w
        .generate(&Region {
            origin: [-(n as f64) * cell, 0.0],
            cell,
            width: 2 * n + 1,
            height: n + 1,
        })
        .unwrap();
    for (cx, off) in [(-1, 0), (0, n)] {
        let c = w
            .chunk(ChunkCoord::new(cx, 0), &MeshOptions::default())
            .unwrap();
        for r in 0..=n {
            for col in 0..=n {
                assert_eq!(
                    c.grid.heights[r * (n + 1) + col].to_bits(),
                    big.height(col + off, r).to_bits()
                );
            }
        }
    }
}

fn sorted(mut v: Vec<Instance>) -> Vec<(u16, [u64; 3], u32, u32)> {
    let mut out: Vec<_> = v
        .drain(..)
        .map(|i| {
            (
                i.species,
                i.position.map(f64::to_bits),
                i.yaw.to_bits(),
                i.scale.to_bits(),
            )
        })
        .collect();
    out.sort();
    out
}

#[test]
fn instances_do_not_depend_on_how_the_world_is_cut() {
    let w = world();
    let mut per_chunk = Vec::new();
    for z in [1, 0] {
        for x in [0, -1] {
            per_chunk.extend(w.chunk_instances(ChunkCoord::new(x, z)));
        }
    }
    let (x0, _) = w.chunk_bounds(ChunkCoord::new(-1, 0));
    let (x1, _) = w.chunk_bounds(ChunkCoord::new(0, 1));
    let (_, z0) = w.chunk_bounds(ChunkCoord::new(-1, 0));
    let (_, z1) = w.chunk_bounds(ChunkCoord::new(0, 1));
    let whole = w.scatter([x0[0], x1[1]], [z0[0], z1[1]]);
    assert!(!whole.is_empty());
    assert_eq!(
        sorted(per_chunk.clone()),
        sorted(whole),
        "chunks and one area agree"
    );
    let unique = sorted(per_chunk.clone()).len();
    assert_eq!(unique, per_chunk.len(), "no instance appears twice");
}

#[test]
fn scatter_spacing_holds_across_chunk_borders() {
    let w = world();
    let species = w.species();
    let mut all = Vec::new();
    for z in 0..2 {
        for x in 0..2 {
            all.extend(w.chunk_instances(ChunkCoord::new(x + 4, z - 1)));
        }
    }
    let mut pairs = 0u64;
    for (i, a) in all.iter().enumerate() {
        for b in &all[i + 1..] {
            if a.species == b.species {
                let s = species[a.species as usize].config.min_spacing;
                let d = ((a.position[0] - b.position[0]).powi(2)
                    + (a.position[2] - b.position[2]).powi(2))
                .sqrt();
                assert!(
                    d >= s,
                    "{} instances {d} m apart, spacing {s}",
                    species[a.species as usize].name
                );
                pairs += 1;
            }
        }
    }
    assert!(pairs > 100, "the test needs instances: {} found", all.len());
    // Instances stand on the terrain.
    for i in all.iter().take(200) {
        let h = f64::from(w.height_at(i.position[0], i.position[2]));
        assert_eq!(h, i.position[1]);
    }
}
