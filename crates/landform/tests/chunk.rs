//! Chunks and scatter: any order and thread count give the same bytes, neighbours share their
//! edges, instances keep their spacing across chunk borders and do not depend on how the world
//! was cut into chunks.

use landform::mesh::MeshOptions;
use landform::scatter::Instance;
use landform::{Chunk, ChunkCoord, ErosionConfig, Region, World, WorldConfig};

use crate::util::{chunk_hashes, chunk_world};

fn world() -> World {
    chunk_world(32, ErosionConfig::default().thermal_iterations)
}

fn block(order: &[(i32, i32)], threads: usize) -> Vec<(ChunkCoord, u64)> {
    let w = world();
    let options = MeshOptions {
        lod: 1,
        ..Default::default()
    };
    chunk_hashes(order, threads, |c| Chunk::new(&w, c, &options).unwrap())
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
    let a = Chunk::new(&w, ChunkCoord::new(-3, 7), &opts).unwrap();
    let east = Chunk::new(&w, ChunkCoord::new(-2, 7), &opts).unwrap();
    let south = Chunk::new(&w, ChunkCoord::new(-3, 8), &opts).unwrap();
    let s = n + 1;
    for k in 0..s {
        assert_eq!(
            a.grid().heights()[k * s + n].to_bits(),
            east.grid().heights()[k * s].to_bits()
        );
        assert_eq!(
            a.grid().heights()[n * s + k].to_bits(),
            south.grid().heights()[k].to_bits()
        );
        for b in 0..a.grid().weights().len() {
            assert_eq!(
                a.grid().weights()[b][k * s + n].to_bits(),
                east.grid().weights()[b][k * s].to_bits()
            );
        }
        assert_eq!(
            a.mesh().vertices()[k * s + n].normal,
            east.mesh().vertices()[k * s].normal
        );
        assert_eq!(
            a.mesh().vertices()[n * s + k].normal,
            south.mesh().vertices()[k].normal
        );
    }
}

#[test]
fn chunks_reassemble_into_one_grid_of_the_same_area() {
    let w = world();
    let n = w.chunk_size();
    let cell = w.config().cell;
    let big = w.generate(
        &Region::new([-(n as f64) * cell, 0.0], cell, 2 * n + 1, n + 1).expect("valid region"),
    );
    for (cx, off) in [(-1, 0), (0, n)] {
        let c = Chunk::new(&w, ChunkCoord::new(cx, 0), &MeshOptions::default()).unwrap();
        for r in 0..=n {
            for col in 0..=n {
                assert_eq!(
                    c.grid().heights()[r * (n + 1) + col].to_bits(),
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
            per_chunk.extend(ChunkCoord::new(x, z).instances(&w));
        }
    }
    let (x0, _) = ChunkCoord::new(-1, 0).bounds(&w);
    let (x1, _) = ChunkCoord::new(0, 1).bounds(&w);
    let (_, z0) = ChunkCoord::new(-1, 0).bounds(&w);
    let (_, z1) = ChunkCoord::new(0, 1).bounds(&w);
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
            all.extend(ChunkCoord::new(x + 4, z - 1).instances(&w));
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

mod eroded {
    use super::*;
    use landform::join::erosion_tiles::ErosionTiles;

    fn small_world() -> World {
        chunk_world(32, 3)
    }

    fn eroded_block(w: &World, order: &[(i32, i32)], threads: usize) -> Vec<(ChunkCoord, u64)> {
        let tiles = ErosionTiles::new(w, 64, 16);
        chunk_hashes(order, threads, |c| {
            Chunk::eroded(w, c, &MeshOptions::default(), &tiles).unwrap()
        })
    }

    /// The explorer's erosion tiles take the biomes' `rainfall` too: where a fifth of the rain
    /// falls, the droplets wear a tile's window less.
    #[test]
    fn erosion_tiles_rain_as_the_biomes_say() {
        let change = |rainfall: f64| {
            let mut config = WorldConfig::preset("default").unwrap();
            config.chunk_size = 32;
            for b in &mut config.biomes {
                b.rainfall = rainfall;
            }
            let w = World::new(&config).unwrap();
            let tiles = ErosionTiles::new(&w, 64, 16);
            let t = tiles.tile_window((0, 0)).unwrap();
            t.eroded()
                .iter()
                .zip(t.base())
                .map(|(a, b)| f64::from((a - b).abs()))
                .sum::<f64>()
        };
        let (wet, dry) = (change(1.0), change(0.2));
        assert!(wet > 0.0);
        assert!(
            dry < 0.8 * wet,
            "a fifth of the rain moves {dry} m against {wet} m"
        );
    }

    #[test]
    fn eroded_chunks_are_the_same_in_any_order_and_thread_count() {
        let w = small_world();
        let forward: Vec<(i32, i32)> = (0..3).flat_map(|z| (0..3).map(move |x| (x, z))).collect();
        let mut backward = forward.clone();
        backward.reverse();
        assert_eq!(
            eroded_block(&w, &forward, 2),
            eroded_block(&w, &backward, 1)
        );
    }

    /// Threads outside rayon's pool (the explorer's chunk workers) asking for the same tiles at
    /// once wait for each other's tiles instead of making them twice: they get the same bytes
    /// as one thread alone, whatever order they finish in.
    #[test]
    fn threads_asking_for_the_same_tiles_at_once_get_the_same_bytes() {
        let w = small_world();
        let coords: Vec<(i32, i32)> = (0..3).flat_map(|z| (0..3).map(move |x| (x, z))).collect();
        let alone = eroded_block(&w, &coords, 1);
        let tiles = ErosionTiles::new(&w, 64, 16);
        let together: Vec<Vec<(ChunkCoord, u64)>> = std::thread::scope(|s| {
            let workers: Vec<_> = (0..3)
                .map(|k| {
                    let (tiles, w, coords) = (&tiles, &w, &coords);
                    s.spawn(move || {
                        let mut order = coords.clone();
                        order.rotate_left(k * 3);
                        let mut out: Vec<(ChunkCoord, u64)> = order
                            .iter()
                            .map(|&(x, z)| {
                                let c = Chunk::eroded(
                                    w,
                                    ChunkCoord::new(x, z),
                                    &MeshOptions::default(),
                                    tiles,
                                )
                                .unwrap();
                                let bytes = crate::util::chunk_bytes(&c);
                                (c.coord(), landform::seed::fnv1a64(&bytes))
                            })
                            .collect();
                        out.sort();
                        out
                    })
                })
                .collect();
            workers.into_iter().map(|h| h.join().unwrap()).collect()
        });
        for got in together {
            assert_eq!(got, alone);
        }
    }

    #[test]
    fn eroded_neighbours_share_their_edges_and_differ_from_the_uneroded_world() {
        let w = small_world();
        let tiles = ErosionTiles::new(&w, 64, 16);
        let opts = MeshOptions::default();
        let n = w.chunk_size();
        let s = n + 1;
        // Chunks 1 and 2 straddle the edge between erosion tiles 0 and 1 (64 cells).
        let a = Chunk::eroded(&w, ChunkCoord::new(1, 0), &opts, &tiles).unwrap();
        let b = Chunk::eroded(&w, ChunkCoord::new(2, 0), &opts, &tiles).unwrap();
        let plain = Chunk::new(&w, ChunkCoord::new(1, 0), &opts).unwrap();
        for k in 0..s {
            assert_eq!(
                a.grid().heights()[k * s + n].to_bits(),
                b.grid().heights()[k * s].to_bits()
            );
            assert_eq!(
                a.mesh().vertices()[k * s + n].normal,
                b.mesh().vertices()[k * s].normal
            );
        }
        assert_ne!(
            a.grid().heights(),
            plain.grid().heights(),
            "erosion changed the chunk"
        );
    }

    /// An eroded chunk is its finish tile's window eroded as one larger field (every step on
    /// the whole window), to the bit.
    #[test]
    fn an_eroded_chunk_is_its_finish_tiles_window_eroded_as_a_larger_field() {
        let w = small_world();
        let tiles = ErosionTiles::new(&w, 64, 16);
        let n = w.chunk_size() as i64;
        let coord = ChunkCoord::new(2, 1);
        let chunk = Chunk::eroded(&w, coord, &MeshOptions::default(), &tiles).unwrap();
        let [x0, z0] = coord.first_sample(n as usize);
        let (tx, tz) = tiles.tile_of(x0, z0);
        let window = tiles.tile_window((tx, tz)).unwrap();
        let (first, eroded) = (window.first(), window.eroded());
        let win = window.size()[0] as i64;
        let tile = tiles.tile_size() as i64;
        let mut compared = 0;
        for r in 0..=n {
            for c in 0..=n {
                let (i, j) = (x0 + c, z0 + r);
                if tiles.tile_of(i, j) != (tx, tz) {
                    continue;
                }
                let got = chunk.grid().heights()[(r * (n + 1) + c) as usize];
                let want = eroded[((j - first[1]) * win + (i - first[0])) as usize];
                assert_eq!(got.to_bits(), want.to_bits(), "sample ({i}, {j})");
                compared += 1;
            }
        }
        assert!(
            compared >= (n * n) as usize,
            "compared {compared} of tile {tile}'s samples"
        );
    }

    /// The rain tiles make one eroded field and the finish tiles settle it exactly: the eroded
    /// world does not depend on the finish tiles' size (a grid across several tiles' edges,
    /// eroded through tiles of 64 and of 48 cells, gets the same bits), where tiles that each
    /// rained on their own would differ by the droplets' whole work along every edge; and a
    /// sliver of a tile, eroded on a window of its own, agrees with it.
    #[test]
    fn the_eroded_world_does_not_depend_on_the_finish_tile_size() {
        let w = small_world();
        let eroded = |tile: usize| {
            let tiles = ErosionTiles::new(&w, tile, 16);
            let at = [-70, 30];
            let mut g = w.generate_lattice(at, w.config().cell, 200, 150).unwrap();
            tiles.erode_grid(&mut g, at).unwrap();
            g
        };
        let (a, b) = (eroded(64), eroded(48));
        let plain = w
            .generate_lattice([-70, 30], w.config().cell, 200, 150)
            .unwrap();
        let moved = a
            .heights()
            .iter()
            .zip(plain.heights())
            .map(|(e, p)| (e - p).abs())
            .fold(0.0f32, f32::max);
        assert!(moved > 1.0, "erosion moved at most {moved} m");
        for (k, (x, y)) in a.heights().iter().zip(b.heights()).enumerate() {
            assert_eq!(x.to_bits(), y.to_bits(), "sample {k}: {x} against {y}");
        }
        // A sliver of a tile is eroded on its own window, not through the whole tile: the same
        // bits as the grid's columns there.
        let tiles = ErosionTiles::new(&w, 64, 16);
        let at = [-70 + 121, 30];
        let mut strip = w.generate_lattice(at, w.config().cell, 3, 150).unwrap();
        tiles.erode_grid(&mut strip, at).unwrap();
        for r in 0..150 {
            for c in 0..3 {
                assert_eq!(
                    strip.height(c, r).to_bits(),
                    a.height(c + 121, r).to_bits(),
                    "strip sample ({c}, {r})"
                );
            }
        }
    }
}

/// Instances made with their chunks, on eroded ground: the same from any chunk in any order,
/// equal to one scatter over the whole block on one larger eroded grid, and standing on the
/// eroded ground rather than the un-eroded world.
mod instances_on_chunks {
    use super::*;
    use landform::join::erosion_tiles::ErosionTiles;
    use landform::join::LatticeGround;
    use landform::scatter;

    fn sorted(mut v: Vec<Instance>) -> Vec<Instance> {
        v.sort_by(|a, b| {
            (a.species, a.position[2], a.position[0])
                .partial_cmp(&(b.species, b.position[2], b.position[0]))
                .expect("finite positions")
        });
        v
    }

    fn block(w: &World, coords: &[(i32, i32)]) -> Vec<Instance> {
        let tiles = ErosionTiles::new(w, 64, 16);
        let species = w.species();
        let mut all = Vec::new();
        for &(x, z) in coords {
            let chunk = Chunk::with_instances(
                w,
                ChunkCoord::new(x, z),
                &MeshOptions::default(),
                Some(&tiles),
                &species,
            )
            .unwrap();
            all.extend_from_slice(chunk.instances());
        }
        sorted(all)
    }

    #[test]
    fn eroded_chunk_instances_are_seamless_and_stand_on_the_eroded_ground() {
        let w = chunk_world(32, 3);
        let coords = [(0, 0), (1, 0), (0, 1), (1, 1)];
        let forward = block(&w, &coords);
        let mut reversed = coords;
        reversed.reverse();
        assert_eq!(forward, block(&w, &reversed));

        let (n, cell) = (w.chunk_size(), w.config().cell);
        let margin = 40;
        let first = [-(margin as i64), -(margin as i64)];
        let side = 2 * n + 1 + 2 * margin;
        let tiles = ErosionTiles::new(&w, 64, 16);
        let mut grid = w.generate_lattice(first, cell, side, side).unwrap();
        tiles.erode_grid(&mut grid, first).unwrap();
        let ground = LatticeGround::new(grid, first, cell);
        let span = 2.0 * n as f64 * cell;
        let whole = sorted(scatter::scatter(
            &w.species(),
            &ground,
            [0.0, span],
            [0.0, span],
        ));
        assert!(whole.len() > 50, "{} instances", whole.len());
        assert_eq!(
            whole, forward,
            "chunks agree with one scatter over the block"
        );

        let moved = forward
            .iter()
            .filter(|i| {
                let plain = f64::from(w.height_at(i.position[0], i.position[2]));
                (i.position[1] - plain).abs() > 0.01
            })
            .count();
        assert!(
            moved * 10 > forward.len(),
            "{moved} of {} stand on eroded ground",
            forward.len()
        );
    }

    #[test]
    fn uneroded_chunk_instances_stand_on_the_world_within_the_lattice_error() {
        let w = chunk_world(32, 3);
        let species = w.species();
        let chunk = Chunk::with_instances(
            &w,
            ChunkCoord::new(-1, 2),
            &MeshOptions::default(),
            None,
            &species,
        )
        .unwrap();
        assert!(!chunk.instances().is_empty());
        let (x, z) = ChunkCoord::new(-1, 2).bounds(&w);
        for i in chunk.instances() {
            assert!((x[0]..x[1]).contains(&i.position[0]) && (z[0]..z[1]).contains(&i.position[2]));
            let exact = f64::from(w.height_at(i.position[0], i.position[2]));
            assert!(
                (i.position[1] - exact).abs() < 1.5,
                "{:?} vs {exact}",
                i.position
            );
        }
    }
}
