//! Medial Axis Transform of a closed surface from the Voronoi diagram of its samples (paper
//! section 3.2): TetGen Delaunay, inner poles (power crust), the pole mesh, a welded
//! single-layer medial surface as a Voronoi subcomplex, and the paper's post-processing.
//!
//! Stages of [`medial_axis`]: [`samples`] (pre-smoothing, normals) -> [`delaunay`] ->
//! [`voronoi`] (circumcentres, inside test) -> [`medial_surface`] (the face selection, which
//! also gives the Delaunay graph and the inner poles) with [`poles`] beside it (and the poles of
//! uncovered samples, [`coverage`]) -> [`postprocess`]; [`ma_format`] reads and writes the `.ma` exchange format.

pub mod coverage;
pub mod delaunay;
pub mod distance;
pub mod error;
pub mod graph;
pub mod inside;
pub mod ma_format;
pub mod medial_surface;
pub mod near;
pub mod ply;
pub mod poles;
pub mod postprocess;
pub mod samples;
pub mod types;
pub mod voronoi;

use std::time::{Duration, Instant};

use medialcad_mesh::check::validate::{require_finite, require_indices_in_range};
use medialcad_mesh::progress::Progress;
use medialcad_mesh::TriMesh;

pub use error::MedialError;
pub use samples::PreSmoothing;
pub use types::MedialMesh;

/// Parameters of the MAT; the defaults follow paper section 3.2 where it gives values.
#[derive(Debug, Clone, PartialEq)]
pub struct MedialOptions {
    /// Smoothing iterations of the samples before the MAT (paper: 10).
    pub pre_smooth_iterations: usize,
    /// Smoothing method of the samples (paper: Laplacian; default Taubin, see [`samples`]).
    pub pre_smoothing: PreSmoothing,
    /// Laplacian iterations on the medial mesh after the MAT (paper: 5).
    pub post_smooth_iterations: usize,
    /// Merge distance as a fraction of the input's mean edge length (paper: 0.25).
    pub merge_fraction: f64,
    /// Chazal–Lieutier lambda as a fraction of the input's mean edge length: Voronoi faces need
    /// a Delaunay edge of at least `2 lambda` (see [`medial_surface`]). 0.5 keeps members down to
    /// one edge length thick (1.0 already drops the thinnest members of the cantilever test).
    pub lambda_fraction: f64,
    /// Dey–Zhao minimum separation angle in degrees (see [`medial_surface`]); 90-degree corner
    /// branches and the bisectors of square bars (separation 90) are kept.
    pub min_separation_angle_deg: f64,
}

impl Default for MedialOptions {
    fn default() -> Self {
        Self {
            pre_smooth_iterations: 10,
            pre_smoothing: PreSmoothing::Taubin,
            post_smooth_iterations: 5,
            merge_fraction: 0.25,
            lambda_fraction: 0.5,
            min_separation_angle_deg: 60.0,
        }
    }
}

/// Counts and timings of one [`medial_axis`] run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MedialStats {
    /// Number of surface samples.
    pub samples: usize,
    /// Number of Delaunay tetrahedra (= Voronoi vertices).
    pub tetrahedra: usize,
    /// Voronoi vertices classified inside.
    pub inside_vertices: usize,
    /// Voronoi vertices rejected as degenerate (flat tetrahedron or failed emptiness check).
    pub degenerate_vertices: usize,
    /// Samples without an inner pole, filled from their neighbours.
    pub pole_fallbacks: usize,
    /// Voronoi faces selected for the medial surface.
    pub voronoi_faces: usize,
    /// Samples no selected Voronoi face touches, whose inner pole was added (see [`coverage`]).
    pub pole_filled_samples: usize,
    /// Wall-clock time per stage, in pipeline order.
    pub timings: Vec<(&'static str, Duration)>,
}

/// Result of [`medial_axis`].
#[derive(Debug, Clone, Default)]
pub struct MedialResult {
    /// The sample positions the MAT was computed from (surface vertices after pre-smoothing);
    /// `touching` indices refer to them.
    pub samples: Vec<glam::DVec3>,
    /// Raw pole mesh: vertex i is the inner pole of sample i, faces are the surface triangles
    /// (paper section 3.2 before post-processing; two layers per sheet).
    pub poles: MedialMesh,
    /// Welded single-layer medial surface, smoothed and merged as in the paper.
    pub medial: MedialMesh,
    /// Counts and timings.
    pub stats: MedialStats,
}

/// Checks that `surface` is usable: finite, indices in range, at least four vertices, and a
/// positive enclosed volume (closed and outward-oriented).
fn validate(surface: &TriMesh) -> Result<(), MedialError> {
    let count = surface.positions.len();
    if count < 4 {
        return Err(MedialError::TooFewSamples(count));
    }
    require_finite(&surface.positions)?;
    require_indices_in_range(count, surface.triangles.iter().map(|t| t.as_slice()))?;
    let volume = surface.signed_volume();
    if volume.is_nan() || volume <= 0.0 {
        return Err(MedialError::NotOutward(volume));
    }
    Ok(())
}

/// Mean length of the `edges` over `positions` (0 without edges), summed in edge order.
fn mean_length(positions: &[glam::DVec3], edges: &[[u32; 2]]) -> f64 {
    let sum: f64 = edges.iter().map(|&[a, b]| positions[a as usize].distance(positions[b as usize])).sum();
    if edges.is_empty() { 0.0 } else { sum / edges.len() as f64 }
}

/// Runs one named stage under `progress` and records its time.
fn stage<T>(progress: &dyn Progress, stats: &mut MedialStats, name: &'static str, f: impl FnOnce() -> T) -> T {
    progress.begin(name, None);
    let start = Instant::now();
    let out = f();
    stats.timings.push((name, start.elapsed()));
    progress.end();
    out
}

/// The Medial Axis Transform of a closed, outward-oriented surface whose vertices are dense
/// samples (remesh it isotropically first): paper section 3.2 with a welded medial surface.
pub fn medial_axis(surface: &TriMesh, options: &MedialOptions, progress: &dyn Progress) -> Result<MedialResult, MedialError> {
    validate(surface)?;
    let mut stats = MedialStats { samples: surface.positions.len(), ..Default::default() };
    // The triangles of each vertex give the smoothing neighbours (their other corners) and the
    // normals; the surface's sorted edges (the pole mesh's edges) follow from the neighbours.
    let n = surface.positions.len();
    let triangles_of = graph::Adjacency::from_cells(n, &surface.triangles);
    let neighbours = triangles_of.cell_neighbours(&surface.triangles);
    let mut smoothed = stage(progress, &mut stats, "pre-smoothing", || {
        TriMesh::new(
            samples::smooth_samples(&surface.positions, &neighbours, options.pre_smooth_iterations, options.pre_smoothing),
            surface.triangles.clone(),
        )
    });
    // TetGen runs on one thread under its lock: what does not need the tetrahedra (the normals,
    // the ray-crossing grid of the inside test, the k-d tree of the emptiness check, the surface
    // edges and their mean length) is built on the other threads meanwhile.
    let (del, ((normals, crossings), ((surface_edges, mean_edge), near))) = stage(progress, &mut stats, "delaunay", || {
        rayon::join(
            || delaunay::delaunay(&smoothed.positions),
            || {
                rayon::join(
                    || {
                        rayon::join(
                            || samples::area_weighted_normals(&smoothed, &triangles_of),
                            || inside::RayCrossings::new(&smoothed.positions, &smoothed.triangles),
                        )
                    },
                    || {
                        rayon::join(
                            || {
                                let edges = neighbours.sorted_edges();
                                let mean = mean_length(&surface.positions, &edges);
                                (edges, mean)
                            },
                            || distance::SampleDistance::new(&smoothed.positions),
                        )
                    },
                )
            },
        )
    });
    let del = del?;
    let points = &smoothed.positions;
    let vor = stage(progress, &mut stats, "voronoi", || voronoi::voronoi_vertices(points, &normals, &del, &near, &crossings));
    // The pole mesh takes over the surface's triangles (the samples keep their positions).
    let surface_triangles = std::mem::take(&mut smoothed.triangles);
    stats.tetrahedra = del.tets.len();
    stats.inside_vertices = vor.class.iter().filter(|&&c| c == voronoi::VertexClass::Inside).count();
    stats.degenerate_vertices = vor.class.iter().filter(|&&c| c == voronoi::VertexClass::Degenerate).count();
    let criteria = medial_surface::FaceCriteria {
        min_edge_length: 2.0 * options.lambda_fraction * mean_edge,
        min_separation_angle: options.min_separation_angle_deg.to_radians(),
    };
    // The Delaunay graph comes out of the selection's pass over the cells; the walk on it
    // measures radii from then on. The cell owns the graph outside the stage closure that fills
    // it, so the walk the closure returns can borrow it into the post-processing.
    let graph = std::cell::OnceCell::new();
    // The pole mesh needs only the Voronoi vertices and the poles: it is built beside the
    // subcomplex's mesh; the poles of uncovered samples, which need its vertices, beside the sort
    // of its edges.
    let (nearest, (poles, fallbacks), raw) = stage(progress, &mut stats, "poles and medial surface", || {
        let selection = medial_surface::select_faces(points, &del, &vor, &criteria);
        let nearest = distance::DelaunayWalk::new(points, graph.get_or_init(|| selection.graph));
        // Radius of a moved centre: the distance to the nearest sample, the empty-ball radius
        // that the Voronoi vertices have by construction (Delaunay emptiness), so no sample is
        // ever inside a re-measured ball; found exactly by a Delaunay walk from the ball's
        // touching samples (see [`distance::DelaunayWalk`]).
        let radius_at = |c: glam::DVec3, touching: &[u32]| nearest.distance(c, touching);
        let pole_tets = selection.poles;
        let (mut welded, pole_mesh) = rayon::join(
            || medial_surface::faces_to_mesh(&del, &vor, &selection.cycles),
            || poles::pole_mesh(points, (surface_triangles, surface_edges), &neighbours, &del, &vor, &pole_tets, &radius_at),
        );
        let ((edges, counts), uncovered) = rayon::join(
            || welded.face_edges(),
            || pole_mesh.as_ref().map(|(poles, _)| coverage::uncovered_poles(&welded, &del, &vor, &pole_tets, &poles.edges, mean_edge)),
        );
        let (poles, fallbacks) = pole_mesh.ok_or(MedialError::NoInnerPole)?;
        (welded.mesh.edges, welded.face_counts) = (edges, counts);
        let filled = uncovered.map_or(0, |u| coverage::add_uncovered_poles(&mut welded, &vor, &u));
        Ok::<_, MedialError>((nearest, (poles, fallbacks), (selection.cycles.len(), filled, welded)))
    })?;
    stats.pole_fallbacks = fallbacks;
    stats.voronoi_faces = raw.0;
    stats.pole_filled_samples = raw.1;
    let medial = stage(progress, &mut stats, "post-processing", || {
        let touching = raw.2.touching(&del);
        let radius_at = |c: glam::DVec3, touching: &[u32]| nearest.distance(c, touching);
        postprocess::postprocess(&raw.2.mesh, &touching, &raw.2.face_counts, options.post_smooth_iterations, options.merge_fraction * mean_edge, &radius_at)
    });
    Ok(MedialResult { samples: smoothed.positions, poles, medial, stats })
}
