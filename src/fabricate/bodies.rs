//! Bodies: edge tubes (swept circles) and vertex balls unioned into a frame; face tiles (the
//! surface offset both ways along its vertex normals, one closed shell per face) minus the
//! frame, so that colour bodies never overlap; for the solid style a core; and their union.

use crate::clearance::{Clearance, FrameTouches, segment_distance};
use crate::decorated::{Colour, DecoratedSurface, EDGE_COLOUR};
use crate::fabricate::drain::{self, Cavity, DrainAction, Drainage};
use crate::fabricate::manifold::{Manifold, ManifoldError};
use crate::fabricate::profile::{CavityPolicy, Profile, Style};
use crate::mesh::inspect::intersecting_pairs;
use crate::mesh::{TriMesh, UnionFind};
use crate::tolerance::{LARGEST_SCALE, ROUNDING};
use glam::DVec3;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::{BTreeSet, HashMap, HashSet};
use std::f64::consts::TAU;
use thiserror::Error;

/// Why a decorated surface could not be made into printable bodies.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum FabricateError {
    /// A Manifold operation failed.
    #[error("Manifold refused {what}: {error}")]
    Manifold {
        /// What was being built, such as a body's name.
        what: String,
        /// Manifold's error.
        error: ManifoldError,
    },
    /// The decorated surface failed validation; `.0` says how.
    #[error("{0}")]
    Input(String),
}

fn manifold_err(what: impl Into<String>) -> impl FnOnce(ManifoldError) -> FabricateError {
    let what = what.into();
    move |error| FabricateError::Manifold { what, error }
}

/// What a body is, for the report and for the expected topology.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// The face tiles of one colour.
    Tiles,
    /// Edge tubes and vertex balls.
    Frame,
    /// The filled inside (solid style).
    Core,
    /// Everything, for a single-material print.
    Union,
}

/// One printable body in millimetres.
#[derive(Clone, Debug)]
pub struct Body {
    /// The body's name: `tiles_<colour>`, `frame`, `vertices` (painted), `core` or `union`.
    pub name: String,
    /// What the body is: tiles, frame, core or union.
    pub role: Role,
    /// The colour it prints in (white for the frame and core).
    pub colour: Colour,
    /// The closed mesh of the solid, mm.
    pub mesh: TriMesh,
    /// Genus of each connected component of its surface, as the construction predicts (sorted).
    pub expected_genus: Vec<i64>,
    /// Boundary components the body must have: one per component of `expected_genus`, less the
    /// sealed cavities among them where the profile forbids those.
    pub expected_boundaries: usize,
    /// Manifold's own volume of the solid.
    pub manifold_volume: f64,
    /// Pieces the boolean left below the smallest printable feature, removed.
    pub debris: Debris,
}

/// Splinters of a boolean: where a tile's cut edge pokes past the tube that cuts it, Manifold
/// leaves closed slivers far below the printable size (a slicer would drop them too).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Debris {
    /// How many splinters were removed.
    pub pieces: usize,
    /// mm³ in all.
    pub volume: f64,
}

/// Removes the components of a solid whose volume is below `min_volume`.
pub(crate) fn without_debris(
    solid: Manifold,
    min_volume: f64,
) -> Result<(Manifold, Debris), ManifoldError> {
    let mesh = solid.to_mesh().mesh;
    let mut debris = Debris::default();
    let mut keep = vec![true; mesh.triangles.len()];
    for component in mesh.components() {
        let volume: f64 = component.iter().map(|&t| mesh.signed_volume(t)).sum();
        if volume < min_volume {
            debris.pieces += 1;
            debris.volume += volume;
            for &t in &component {
                keep[t] = false;
            }
        }
    }
    if debris.pieces == 0 {
        return Ok((solid, debris));
    }
    Ok((Manifold::from_mesh(&mesh.submesh(|t| keep[t]))?, debris))
}

/// The bodies of one print, and their union with each triangle's body (through original IDs).
#[derive(Clone, Debug)]
pub struct Fabrication {
    /// The style the bodies were built in.
    pub style: Style,
    /// The colour bodies, the frame (or vertex balls) and the core, as the style has them.
    pub bodies: Vec<Body>,
    /// The union of all bodies, with one original ID per body.
    pub union: Body,
    /// For each triangle of the union, the index of the body it came from.
    pub union_body_of_triangle: Vec<usize>,
    /// Σ body volumes (with their removed splinters) − union volume: zero when no two bodies
    /// overlap.
    pub overlap_volume: f64,
    /// Edge gap and face opening of the surface scaled for the print, mm.
    pub clearance: Clearance,
    /// Where the frame's tubes and balls touch as the map's edges and vertices do not.
    pub touches: FrameTouches,
    /// The surface the print was built on, in the print's place.
    pub surface: PrintSurface,
    /// The sealed cavities of the print and the escape holes drilled into them.
    pub drainage: Drainage,
}

/// The decorated surface as printed (mm, standing where the print stands), with the reach of
/// the bodies around it: what escape holes are placed by.
#[derive(Clone, Debug)]
pub struct PrintSurface {
    /// The surface, scaled and moved as the print.
    pub surface: DecoratedSurface,
    /// How far the tiles reach outward of the surface, mm.
    pub outward: f64,
    /// How far the tiles (or the paint) reach inward, mm.
    pub inward: f64,
    /// The edge tubes' radius, mm; None without tubes.
    pub tube_radius: Option<f64>,
    /// Segments around each tube and ball.
    pub segments: u32,
    /// Each map vertex's ball radius, mm, in the order of the surface's vertices.
    pub ball_radii: Vec<f64>,
}

impl PrintSurface {
    /// The smallest and the largest vertex ball radius, mm (0 without vertices).
    pub fn ball_range(&self) -> [f64; 2] {
        let radii = self.ball_radii.iter().copied();
        let largest = radii.clone().fold(0.0, f64::max);
        [radii.fold(largest, f64::min), largest]
    }
}

/// Builds the print of a decorated surface with a profile; `style` overrides the profile's.
/// Where the union encloses a sealed cavity the profile's process forbids, the profile's policy
/// drills escape holes into it or builds the solid style instead ([`Fabrication::drainage`]
/// says which).
pub fn fabricate(
    surface: &DecoratedSurface,
    profile: &Profile,
    style: Option<Style>,
) -> Result<Fabrication, FabricateError> {
    let built = fabricate_sealed(surface, profile, style)?;
    if profile.cavities.sealed_ok {
        return Ok(built);
    }
    let cavities = drain::sealed_cavities(&built.union.mesh);
    if cavities.is_empty() {
        return Ok(built);
    }
    match profile.cavities.policy {
        CavityPolicy::Drill => drain::drill(built, cavities, profile),
        CavityPolicy::Solid => {
            let mut solid = fabricate_sealed(surface, profile, Some(Style::Solid))?;
            solid.drainage = Drainage {
                action: DrainAction::Solid,
                cavities: cavities
                    .iter()
                    .map(|c| Cavity {
                        volume: c.volume,
                        genus: c.genus,
                        holes: Vec::new(),
                    })
                    .collect(),
                holes: Vec::new(),
                replaced_style: Some(built.style),
            };
            Ok(solid)
        }
    }
}

/// The print as its style builds it, sealed cavities and all: the surface placed and measured,
/// the frame, every Manifold input in a fixed order, the booleans, and the bodies on the bed.
fn fabricate_sealed(
    surface: &DecoratedSurface,
    profile: &Profile,
    style: Option<Style>,
) -> Result<Fabrication, FabricateError> {
    let style = style.unwrap_or(profile.print.style);
    let placed = Placed::of(surface, profile, style)?;
    let segments = profile.tessellation.circle_segments;
    let tubes = placed.reach.tubes;
    let frame = frame(
        &placed.surface,
        &placed.normals,
        tubes,
        &placed.balls,
        segments,
    )?;
    let frame_mesh = frame.to_mesh().mesh;
    let frame_volume = frame.volume();
    let inputs = BooleanInputs::make(&placed, &frame, &frame_mesh, style)?;
    let mut body_of_id = inputs.body_of_id.clone();
    let frame_id = inputs.frame_id;
    let (mut bodies, union) = inputs.run(&placed.surface, profile)?;
    let frame_body = bodies.len();
    if let Some(id) = frame_id {
        body_of_id.insert(id, frame_body);
    }
    let counts = FrameCounts::of(&placed.surface, tubes.is_some());
    bodies.push(counts.frame_body(frame_mesh, frame_volume));
    let out = union.to_mesh();
    let union_body_of_triangle = out
        .original_id
        .iter()
        .map(|id| body_of_id.get(id).copied().unwrap_or(frame_body))
        .collect();
    let union_volume = union.volume();
    // The union keeps the splinters removed from the colour bodies (there they are fused to
    // the rest), so they count on the bodies' side.
    let overlap_volume = bodies
        .iter()
        .map(|b| b.manifold_volume + b.debris.volume)
        .sum::<f64>()
        - union_volume;
    let mut union = counts.union_body(out.mesh, union_volume, style, profile);
    let Placed {
        mut surface,
        reach,
        clearance,
        touches,
        balls,
        ..
    } = placed;
    centre_on_bed(&mut bodies, &mut union, &mut surface);
    let surface = PrintSurface {
        surface,
        outward: reach.outward.unwrap_or(0.0),
        inward: reach.inward,
        tube_radius: tubes,
        segments,
        ball_radii: balls,
    };
    Ok(Fabrication {
        style,
        bodies,
        union,
        union_body_of_triangle,
        overlap_volume,
        clearance,
        touches,
        surface,
        drainage: Drainage::default(),
    })
}

/// The surface coloured, scaled and placed for the print, with what is measured on it before
/// any boolean and the offset layers the tiles are cut from.
struct Placed {
    surface: DecoratedSurface,
    reach: Reach,
    clearance: Clearance,
    touches: FrameTouches,
    /// Vertex normals at the scale of the offset they carry.
    normals: Vec<DVec3>,
    /// The ball radius of each map vertex, in the order of `surface.vertices`.
    balls: Vec<f64>,
    layers: Layers,
    tiles: TileCuts,
}

impl Placed {
    fn of(
        surface: &DecoratedSurface,
        profile: &Profile,
        style: Style,
    ) -> Result<Placed, FabricateError> {
        let mut surface = surface.clone();
        surface
            .validate()
            .map_err(|e| FabricateError::Input(e.to_string()))?;
        surface.colour_faces(profile.colours.limit as usize);
        let reach = Reach::of(style, profile);
        let (scale, shift) = print_fit(&surface, &surface.mesh.vertex_normals(), profile, &reach);
        surface.mesh.transform(scale, shift);
        let clearance = Clearance::of(&surface);
        let balls = ball_radii(&surface, style, &reach, profile);
        // Without tubes nothing can touch but balls, which the genus of their body counts.
        let touches = match reach.tubes {
            Some(r_tube) => FrameTouches::of(&surface, 1.0, r_tube, reach.r_ball),
            None => FrameTouches::default(),
        };
        // In millimetres now: normals at the scale of the offset they carry.
        let normals = surface.mesh.normals_at_scale(profile.shell.thickness / 2.0);
        let tiles = TileCuts::new(&surface);
        let layers = match style {
            Style::Painted => Layers::paint(&surface, &tiles, &normals, reach.inward),
            Style::Shell => Layers::shell(&surface.mesh, &normals, reach.inward),
            _ => Layers::offset(
                &surface.mesh,
                &normals,
                reach.outward.unwrap_or(0.0),
                reach.inward,
            ),
        };
        Ok(Placed {
            surface,
            reach,
            clearance,
            touches,
            normals,
            balls,
            layers,
            tiles,
        })
    }

    /// The mesh the union is built from, with one label per colour: whole surfaces, not the
    /// bodies (whose cut faces coincide with the frame's and would leave slivers) — the closed
    /// shell or the filled surface; None for wire, whose union is the frame.
    fn skin_mesh(&self, style: Style) -> Option<(TriMesh, Vec<u32>)> {
        let surface = &self.surface;
        match style {
            Style::Wire => None,
            Style::Shell => {
                let mut shell = self.layers.top_mesh(&surface.mesh);
                let mut bottom = self.layers.bottom_mesh(&surface.mesh);
                for t in &mut bottom.triangles {
                    t.swap(1, 2);
                }
                shell.append(&bottom);
                let mut labels = surface.colour_of_triangle.clone();
                labels.extend_from_slice(&surface.colour_of_triangle);
                Some((shell, labels))
            }
            Style::Solid | Style::Painted => {
                Some((surface.mesh.clone(), surface.colour_of_triangle.clone()))
            }
        }
    }
}

/// One colour's tiles and its own copy of the frame, to be cut from them.
struct ColourInput {
    colour: usize,
    faces: usize,
    /// Its tiles, one component each.
    tiles: Manifold,
    frame: Manifold,
}

/// Every Manifold solid of a print, made before any boolean. Manifold numbers each solid it
/// makes from one counter, and its booleans' output depends on those numbers (solids made side
/// by side gave a different frame each time), so every input is made in [`BooleanInputs::make`]
/// in a fixed order; only the booleans run side by side.
struct BooleanInputs {
    colours: Vec<ColourInput>,
    /// The core and its own copy of the frame (solid and painted).
    core: Option<(Manifold, Manifold)>,
    /// The frame as an original solid, with its own ID in the union.
    frame: Manifold,
    frame_id: Option<u32>,
    /// The thickened surface, one original ID per colour (None for wire).
    skin: Option<Manifold>,
    /// The body (colour index) of each of the skin's original IDs.
    body_of_id: HashMap<u32, usize>,
}

impl BooleanInputs {
    fn make(
        placed: &Placed,
        frame: &Manifold,
        frame_mesh: &TriMesh,
        style: Style,
    ) -> Result<BooleanInputs, FabricateError> {
        let surface = &placed.surface;
        let skin_mesh = placed.skin_mesh(style);
        let mut colours = Vec::new();
        if style != Style::Wire {
            for c in 0..surface.palette.len() {
                colours.push(ColourInput::make(placed, c, frame_mesh)?);
            }
        }
        let core = if matches!(style, Style::Solid | Style::Painted) {
            let core = Manifold::from_mesh(&placed.layers.bottom_mesh(&surface.mesh))
                .map_err(manifold_err("the core"))?;
            let frame = Manifold::from_mesh(frame_mesh).map_err(manifold_err("the frame"))?;
            Some((core, frame))
        } else {
            None
        };
        let frame = frame.as_original();
        let frame_id = frame.original_id();
        let mut body_of_id: HashMap<u32, usize> = HashMap::new();
        let skin = match skin_mesh {
            None => None,
            Some((mesh, labels)) => {
                let (skin, ids) = Manifold::from_labelled_mesh(&mesh, &labels)
                    .map_err(manifold_err("the thickened surface"))?;
                body_of_id.extend(ids.into_iter().map(|(id, c)| (id, c as usize)));
                Some(skin)
            }
        };
        Ok(BooleanInputs {
            colours,
            core,
            frame,
            frame_id,
            skin,
            body_of_id,
        })
    }

    /// The colour bodies (and the core) cut from the frame, beside the union of skin and frame.
    fn run(
        self,
        surface: &DecoratedSurface,
        profile: &Profile,
    ) -> Result<(Vec<Body>, Manifold), FabricateError> {
        let BooleanInputs {
            colours,
            core,
            frame,
            skin,
            ..
        } = self;
        let genus = surface.genus as i64;
        let min_piece = profile.limits.min_feature.powi(3);
        let palette = &surface.palette;
        let (cut, joined) = rayon::join(
            move || -> Result<Vec<Body>, FabricateError> {
                let mut bodies = colours
                    .into_par_iter()
                    .map(|input| input.cut(palette, min_piece))
                    .collect::<Vec<_>>()
                    .into_iter()
                    .collect::<Result<Vec<_>, _>>()?;
                if let Some((core, frame)) = core {
                    bodies.push(core_body(core, &frame, genus)?);
                }
                Ok(bodies)
            },
            move || -> Result<Manifold, FabricateError> {
                match skin {
                    None => Ok(frame),
                    Some(skin) => skin.union(&frame).map_err(manifold_err("the union")),
                }
            },
        );
        Ok((cut?, joined?))
    }
}

impl ColourInput {
    /// The tiles of colour `c`, one solid per face, and a copy of the frame.
    fn make(
        placed: &Placed,
        c: usize,
        frame_mesh: &TriMesh,
    ) -> Result<ColourInput, FabricateError> {
        let surface = &placed.surface;
        let faces: BTreeSet<u32> = (0..surface.mesh.triangles.len())
            .filter(|&k| surface.colour_of_triangle[k] == c as u32)
            .map(|k| surface.face_of_triangle[k])
            .collect();
        // The tiles side by side in one solid, not unioned: tiles of one colour touch where
        // they meet at a vertex, inside its ball, and their union left crossings at the ball's
        // surface once the frame was cut away (R12.3, whose two vertices each have 48 faces).
        let mut all = TriMesh::default();
        for &f in &faces {
            all.append(&placed.tiles.tile(&placed.layers, f));
        }
        let tiles = Manifold::from_mesh(&all).map_err(|error| {
            let bad = faces
                .iter()
                .find(|&&f| Manifold::from_mesh(&placed.tiles.tile(&placed.layers, f)).is_err());
            let what = match bad {
                Some(f) => format!("the tile of face {f}"),
                None => format!("the tiles of colour {c}"),
            };
            FabricateError::Manifold { what, error }
        })?;
        let frame = Manifold::from_mesh(frame_mesh).map_err(manifold_err("the frame"))?;
        Ok(ColourInput {
            colour: c,
            faces: faces.len(),
            tiles,
            frame,
        })
    }

    /// The colour's body: its tiles minus the frame, without pieces too small to print (smaller
    /// than a cube of the smallest feature, `min_piece`).
    fn cut(self, palette: &[Colour], min_piece: f64) -> Result<Body, FabricateError> {
        let colour = &palette[self.colour];
        let (tiles, debris) = self
            .tiles
            .difference(&self.frame)
            .and_then(|t| without_debris(t, min_piece))
            .map_err(manifold_err(format!("the {} tiles", colour.name)))?;
        Ok(Body {
            name: format!("tiles_{}", colour.name),
            role: Role::Tiles,
            colour: colour.clone(),
            mesh: tiles.to_mesh().mesh,
            expected_genus: vec![0; self.faces],
            expected_boundaries: self.faces,
            manifold_volume: tiles.volume(),
            debris,
        })
    }
}

/// The colour of the frame, the core and the union.
fn edge_colour() -> Colour {
    Colour {
        name: EDGE_COLOUR.0.to_string(),
        rgb: EDGE_COLOUR.1,
    }
}

/// The core (the filled surface) minus the frame: one handlebody of the surface's genus.
fn core_body(core: Manifold, frame: &Manifold, genus: i64) -> Result<Body, FabricateError> {
    let core = core.difference(frame).map_err(manifold_err("the core"))?;
    Ok(Body {
        name: "core".into(),
        role: Role::Core,
        colour: edge_colour(),
        mesh: core.to_mesh().mesh,
        expected_genus: vec![genus],
        expected_boundaries: 1,
        manifold_volume: core.volume(),
        debris: Debris::default(),
    })
}

/// What the frame's and the union's expected topology follow from: the map's edges and
/// vertices, the surface's genus, and whether there are tubes.
struct FrameCounts {
    edges: i64,
    vertices: i64,
    genus: i64,
    tubes: bool,
}

impl FrameCounts {
    fn of(surface: &DecoratedSurface, tubes: bool) -> FrameCounts {
        FrameCounts {
            edges: surface.edges.len() as i64,
            vertices: surface.vertices.len() as i64,
            genus: surface.genus as i64,
            tubes,
        }
    }

    /// The frame: with tubes one body of the graph's genus E − V + 1; without, one ball per
    /// vertex.
    fn frame_body(&self, mesh: TriMesh, volume: f64) -> Body {
        let (e, v) = (self.edges, self.vertices);
        Body {
            name: if self.tubes { "frame" } else { "vertices" }.into(),
            role: Role::Frame,
            colour: edge_colour(),
            mesh,
            expected_genus: match self.tubes {
                true => vec![e - v + 1],
                false => vec![0; v as usize],
            },
            expected_boundaries: match self.tubes {
                true => 1,
                false => v as usize,
            },
            manifold_volume: volume,
            debris: Debris::default(),
        }
    }

    /// The union of every body, as the style expects it.
    fn union_body(&self, mesh: TriMesh, volume: f64, style: Style, profile: &Profile) -> Body {
        let genus = self.genus;
        Body {
            name: "union".into(),
            role: Role::Union,
            colour: edge_colour(),
            mesh,
            expected_genus: match style {
                Style::Shell => vec![genus, genus],
                Style::Solid | Style::Painted => vec![genus],
                Style::Wire => vec![self.edges - self.vertices + 1],
            },
            // The shell's inside is a sealed cavity: a boundary component the profile may
            // forbid.
            expected_boundaries: match style {
                Style::Shell if !profile.cavities.sealed_ok => 1,
                Style::Shell => 2,
                _ => 1,
            },
            manifold_volume: volume,
            debris: Debris::default(),
        }
    }
}

/// Moves the bodies, the union and the surface together, exactly onto the bed and centred (as
/// the tessellated balls and tubes came out).
fn centre_on_bed(bodies: &mut [Body], union: &mut Body, surface: &mut DecoratedSurface) {
    let Some(bb) = union.mesh.bounding_box() else {
        return;
    };
    let shift = DVec3::new(
        -(bb.min[0] + bb.max[0]) / 2.0,
        -(bb.min[1] + bb.max[1]) / 2.0,
        -bb.min[2],
    );
    for b in bodies.iter_mut().chain([union]) {
        b.mesh.transform(1.0, shift);
    }
    surface.mesh.transform(1.0, shift);
}

/// The scale at which a surface prints with a profile and style (see [`print_fit`]): what
/// checks made before any boolean must measure at.
pub fn print_scale(surface: &DecoratedSurface, profile: &Profile, style: Option<Style>) -> f64 {
    let reach = Reach::of(style.unwrap_or(profile.print.style), profile);
    print_fit(surface, &surface.mesh.vertex_normals(), profile, &reach).0
}

/// How far a style's bodies reach from the surface, in mm.
struct Reach {
    /// The tiles outward (shell: half the thickness; solid, painted: not at all), or None where
    /// there are no tiles (wire).
    outward: Option<f64>,
    /// The tiles inward: half the shell's thickness, or, painted, half the thinnest wall the
    /// profile prints (one line of an FDM nozzle) — paint needs no more, and a deeper skin has
    /// the walls of R7.1's narrowest faces, 1.7 mm apart at 100 mm, run through each other where
    /// the surface bulges; 0 without tiles.
    inward: f64,
    /// The radius of the edge tubes (None: a painted print has none).
    tubes: Option<f64>,
    /// The radius of the vertex balls.
    r_ball: f64,
}

impl Reach {
    fn of(style: Style, profile: &Profile) -> Reach {
        let half = profile.shell.thickness / 2.0;
        let (tube, ball) = (profile.wire.tube_radius, profile.wire.ball_radius);
        match style {
            Style::Shell => Reach {
                outward: Some(half),
                inward: half,
                tubes: Some(tube),
                r_ball: ball,
            },
            Style::Solid => Reach {
                outward: Some(0.0),
                inward: half,
                tubes: Some(tube),
                r_ball: ball,
            },
            Style::Wire => Reach {
                outward: None,
                inward: 0.0,
                tubes: Some(tube),
                r_ball: ball,
            },
            // Its balls only mark the vertices and keep tiles of one colour that meet there
            // apart, for which the tube's radius (more than the skin is deep) is enough.
            Style::Painted => Reach {
                outward: Some(0.0),
                inward: profile.limits.min_wall / 2.0,
                tubes: None,
                r_ball: tube,
            },
        }
    }
}

/// A painted print's vertex ball is at most this share of the distance to the nearest other map
/// vertex: each of two balls is then at most 0.45 of their distance, so they stay a tenth of it
/// apart (R14.1 at 100 mm has 14 pairs of vertices 2.8 mm apart, under two tube radii, and 142
/// bodies for its 156 balls). The same share of the distance to the nearest edge keeps a ball
/// off the far side of each face at the vertex.
const BALL_SHARE: f64 = 0.45;

/// The ball radius of each map vertex: the style's, except that a painted print's balls only
/// mark the vertices, each shrunk to [`BALL_SHARE`] of the distance to the nearest other vertex
/// and to the nearest edge not at it ([`other_edge_distance`]), but not below
/// twice the skin's depth and the smallest feature (so that it still cuts the skin through, the
/// sphere's faces lying inside its radius, and prints). Measured on the surface at print scale.
fn ball_radii(
    surface: &DecoratedSurface,
    style: Style,
    reach: &Reach,
    profile: &Profile,
) -> Vec<f64> {
    if style != Style::Painted {
        return vec![reach.r_ball; surface.vertices.len()];
    }
    let centres: Vec<DVec3> = surface
        .vertices
        .iter()
        .map(|&v| surface.mesh.positions[v as usize])
        .collect();
    let floor = (2.0 * reach.inward).max(profile.limits.min_feature);
    surface
        .vertices
        .par_iter()
        .zip(&centres)
        .enumerate()
        .map(|(i, (&v, &c))| {
            let nearest = centres
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, &d)| (d - c).length())
                .fold(f64::INFINITY, f64::min);
            (BALL_SHARE * nearest.min(other_edge_distance(surface, v, c)))
                .max(floor)
                .min(reach.r_ball)
        })
        .collect()
}

/// How close the map edges that do not end at map vertex `v` (at `centre`) come to it. A ball reaching one
/// cuts across the face between them: R19.20′ at 100 mm has faces with a neck under two
/// tube radii wide between a vertex and an edge across it, and its balls of the tube's radius
/// cut each of its 12 faces in two (of 1.05 mm, they did not).
fn other_edge_distance(surface: &DecoratedSurface, v: u32, centre: DVec3) -> f64 {
    let at = |w: &u32| surface.mesh.positions[*w as usize];
    surface
        .edges
        .iter()
        .filter(|edge| edge.first() != Some(&v) && edge.last() != Some(&v))
        .flat_map(|edge| edge.windows(2))
        .map(|pair| segment_distance(centre, centre, at(&pair[0]), at(&pair[1])).0)
        .fold(f64::INFINITY, f64::min)
}

/// The scale and shift that give the finished print's bounding box the profile's size as its
/// longest side (offsets, tubes and balls keep their sizes in mm, so the scale is found by
/// bisection), centred on the origin in x and y and standing on z = 0.
fn print_fit(
    surface: &DecoratedSurface,
    normals: &[DVec3],
    profile: &Profile,
    reach: &Reach,
) -> (f64, DVec3) {
    let size = profile.print.size;
    let (skin, r_tube, r_ball) = (reach.outward, reach.tubes.unwrap_or(0.0), reach.r_ball);
    let on_edges: BTreeSet<u32> = surface.edges.iter().flatten().copied().collect();
    let balls: BTreeSet<u32> = surface.vertices.iter().copied().collect();
    let extent = |s: f64| {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        let mut include = |p: DVec3| {
            lo = lo.min(p);
            hi = hi.max(p);
        };
        for (v, (&p, &n)) in surface.mesh.positions.iter().zip(normals).enumerate() {
            let p = p * s;
            if let Some(out) = skin {
                include(p + n * out);
            }
            let v = v as u32;
            let r = if balls.contains(&v) {
                r_ball
            } else if on_edges.contains(&v) {
                r_tube
            } else {
                continue;
            };
            include(p - DVec3::splat(r));
            include(p + DVec3::splat(r));
        }
        (lo, hi)
    };
    let longest = |s: f64| {
        let (lo, hi) = extent(s);
        (hi - lo).max_element()
    };
    let (mut a, mut b) = (0.0, 1.0);
    while longest(b) < size && b < LARGEST_SCALE {
        b *= 2.0;
    }
    for _ in 0..60 {
        let m = (a + b) / 2.0;
        if longest(m) < size { a = m } else { b = m }
    }
    let (lo, hi) = extent(a);
    (
        a,
        DVec3::new(-(lo.x + hi.x) / 2.0, -(lo.y + hi.y) / 2.0, -lo.z),
    )
}

/// cos 25°: rings of radius r in the bisecting planes of samples r/2 apart cross inside the tube
/// once two neighbouring turns β₁, β₂ have tan(β₁/2) + tan(β₂/2) > 1/2 (28° each), so sharper
/// turns end the sweep at a joint ball (sized to cover the rings, see [`inscribed_fraction`]).
const JOINT_COS: f64 = 0.906;
/// A joint ball whose faces lie a little outside the tube's rings, so that the tube's end caps
/// lie inside it (the faces of a coarse ball cut well inside its radius).
const JOINT_BALL: f64 = 1.05;

/// How far the frame reaches from an edge's centre line, in tube radii: a ring in a bend is
/// stretched by at most 1 / cos(half the sharpest turn a sweep takes, [`JOINT_COS`]), and a joint
/// ball has radius [`JOINT_BALL`] over its inscribed fraction.
pub(crate) fn frame_reach(segments: u32) -> f64 {
    let ring = 1.0 / (JOINT_COS.acos() / 2.0).cos();
    ring.max(JOINT_BALL / inscribed_fraction(segments))
}

/// How far the nearest face of a ball of `segments` lies from its centre, as a fraction of its
/// radius: 0.92 at 8 segments, where the caps of a tube of the ball's radius poke out as slivers.
fn inscribed_fraction(segments: u32) -> f64 {
    let ball = Manifold::sphere(DVec3::ZERO, 1.0, segments).to_mesh().mesh;
    (0..ball.triangles.len())
        .map(|t| {
            let [a, b, c] = ball.corners(t);
            (b - a).cross(c - a).normalize_or_zero().dot(a).abs()
        })
        .fold(1.0, f64::min)
}

/// The frame: a tube of radius `tubes` along every edge polyline (none when None) and a ball at
/// every map vertex (of the radius `balls` gives it, in the order of the surface's vertices),
/// unioned.
fn frame(
    surface: &DecoratedSurface,
    normals: &[DVec3],
    tubes: Option<f64>,
    balls: &[f64],
    segments: u32,
) -> Result<Manifold, FabricateError> {
    let r_ball = balls.iter().copied().fold(0.0, f64::max);
    // The pieces as plain data first: tube meshes and balls, each with a point to sort by.
    enum Piece {
        Tube(usize, TriMesh),
        Ball(DVec3, f64),
    }
    let mut pieces: Vec<(DVec3, Piece)> = Vec::new();
    let (r_tube, edges) = match tubes {
        Some(r) => (r, &surface.edges[..]),
        None => (0.0, &[][..]),
    };
    let joint_radius = r_tube * JOINT_BALL / inscribed_fraction(segments);
    for (k, line) in edges.iter().enumerate() {
        let points: Vec<DVec3> = line
            .iter()
            .map(|&v| surface.mesh.positions[v as usize])
            .collect();
        let ups: Vec<DVec3> = line.iter().map(|&v| normals[v as usize]).collect();
        let (points, ups) = centre_line(&points, &ups, r_tube);
        // Near the edge's ends the tubes of neighbouring edges run close and a joint ball would
        // bridge them; the vertex ball covers those bends.
        let clear = r_ball + 2.0 * r_tube;
        for (from, to, joint) in sweeps(&points, clear) {
            let mesh = tube(&points[from..=to], &ups[from..=to], r_tube, segments);
            pieces.push(((points[from] + points[to]) / 2.0, Piece::Tube(k, mesh)));
            if joint {
                pieces.push((points[to], Piece::Ball(points[to], joint_radius)));
            }
        }
    }
    for (&v, &r) in surface.vertices.iter().zip(balls) {
        let centre = surface.mesh.positions[v as usize];
        pieces.push((centre, Piece::Ball(centre, r)));
    }
    // Two halves, split across the longest side of the box, unioned side by side (Manifold is
    // built here without its own threads), then joined. The solids are made here in one order
    // (see `fabricate`: Manifold's booleans depend on the numbers it gives its solids).
    let axis = surface.mesh.bounding_box().map_or(0, |b| {
        let size = b.size();
        (0..3).fold(0, |a, i| if size[i] > size[a] { i } else { a })
    });
    pieces.sort_by(|a, b| a.0[axis].total_cmp(&b.0[axis]));
    let mut solids = pieces
        .into_iter()
        .map(|(_, piece)| match piece {
            Piece::Tube(k, mesh) => {
                Manifold::from_mesh(&mesh).map_err(manifold_err(format!("the tube of edge {k}")))
            }
            Piece::Ball(centre, r) => Ok(Manifold::sphere(centre, r, segments)),
        })
        .collect::<Result<Vec<_>, _>>()?;
    let right = solids.split_off(solids.len() / 2);
    let union_of =
        |half: Vec<Manifold>| Manifold::union_all(&half).map_err(manifold_err("the frame"));
    let (left, right) = rayon::join(move || union_of(solids), move || union_of(right));
    left?.union(&right?).map_err(manifold_err("the frame"))
}

/// The stretches of a centre line a ring can follow, as (first, last sample, joint ball at the
/// last): split where the line turns harder than [`JOINT_COS`], except within `clear` of the
/// line's ends.
pub fn sweeps(points: &[DVec3], clear: f64) -> Vec<(usize, usize, bool)> {
    let (start, end) = (points[0], points[points.len() - 1]);
    let mut out = Vec::new();
    let mut from = 0;
    for i in 1..points.len() {
        let last = i + 1 == points.len();
        let bends = !last
            && (points[i] - start).length() > clear
            && (points[i] - end).length() > clear
            && {
                let (back, ahead) = (points[i] - points[i - 1], points[i + 1] - points[i]);
                back.normalize_or_zero().dot(ahead.normalize_or_zero()) < JOINT_COS
            };
        if bends || last {
            out.push((from, i, bends));
            from = i;
        }
    }
    out
}

/// The centre line of an edge's tube: the edge polyline crosses mesh triangles in short, kinked
/// segments, and rings swept along them cut through each other. So the polyline is resampled at
/// half the tube's radius, which a swept ring can follow; the samples stay on the polyline (even
/// light smoothing pulls a curved edge off the cut it must cover).
pub fn centre_line(points: &[DVec3], ups: &[DVec3], r: f64) -> (Vec<DVec3>, Vec<DVec3>) {
    let m = points.len();
    if m < 3 {
        return (points.to_vec(), ups.to_vec());
    }
    let p = points;
    let mut arc = vec![0.0; m];
    for i in 1..m {
        arc[i] = arc[i - 1] + (p[i] - p[i - 1]).length();
    }
    let length = arc[m - 1];
    let pieces = ((2.0 * length / r).round() as usize).max(1);
    let mut out_p = Vec::with_capacity(pieces + 1);
    let mut out_u = Vec::with_capacity(pieces + 1);
    let mut j = 0;
    for k in 0..=pieces {
        let s = length * k as f64 / pieces as f64;
        while j + 2 < m && arc[j + 1] < s {
            j += 1;
        }
        let span = (arc[j + 1] - arc[j]).max(ROUNDING);
        let f = ((s - arc[j]) / span).clamp(0.0, 1.0);
        out_p.push(p[j].lerp(p[j + 1], f));
        out_u.push(ups[j].lerp(ups[j + 1], f).normalize_or_zero());
    }
    (out_p, out_u)
}

/// A closed tube of radius `r` swept along a polyline: rings of `segments` points in the plane
/// bisecting each corner, oriented by `ups` (the surface normal), capped flat at both ends.
pub fn tube(points: &[DVec3], ups: &[DVec3], r: f64, segments: u32) -> TriMesh {
    let m = points.len();
    let s = segments.max(3);
    let mut mesh = TriMesh::default();
    for i in 0..m {
        let back = if i > 0 {
            (points[i] - points[i - 1]).normalize_or_zero()
        } else {
            DVec3::ZERO
        };
        let ahead = if i + 1 < m {
            (points[i + 1] - points[i]).normalize_or_zero()
        } else {
            DVec3::ZERO
        };
        let t = (back + ahead).normalize_or_zero();
        let mut u = ups[i] - t * ups[i].dot(t);
        if u.length_squared() < ROUNDING {
            u = t.any_orthonormal_vector();
        }
        let u = u.normalize();
        let w = t.cross(u);
        // In a corner the ring is stretched across the bend so the tube keeps its radius.
        let cos_half = back.dot(t).max(ahead.dot(t)).clamp(0.3, 1.0);
        let across = if i > 0 && i + 1 < m {
            (ahead - back).normalize_or_zero()
        } else {
            DVec3::ZERO
        };
        for j in 0..s {
            let theta = TAU * j as f64 / s as f64;
            let d = u * theta.cos() + w * theta.sin();
            let stretch = if across == DVec3::ZERO {
                1.0
            } else {
                let along = d.dot(across);
                1.0 + along * along * (1.0 / cos_half - 1.0)
            };
            mesh.positions.push(points[i] + d * (r * stretch));
        }
    }
    let ring = |i: usize, j: u32| (i as u32) * s + (j % s);
    for i in 0..m - 1 {
        for j in 0..s {
            let (a, b, c, d) = (
                ring(i, j),
                ring(i, j + 1),
                ring(i + 1, j + 1),
                ring(i + 1, j),
            );
            mesh.triangles.push([a, b, c]);
            mesh.triangles.push([a, c, d]);
        }
    }
    let start = mesh.positions.len() as u32;
    mesh.positions.push(points[0]);
    mesh.positions.push(points[m - 1]);
    for j in 0..s {
        mesh.triangles.push([start, ring(0, j + 1), ring(0, j)]);
        mesh.triangles
            .push([start + 1, ring(m - 1, j), ring(m - 1, j + 1)]);
    }
    mesh
}

/// Where the tiles' two faces lie: every surface vertex moved out to the top and in to the
/// bottom.
pub struct Layers {
    /// The top layer: each surface vertex moved outward along its normal.
    pub top: Vec<DVec3>,
    /// The bottom layer: each surface vertex moved inward along its normal.
    pub bottom: Vec<DVec3>,
}

impl Layers {
    /// The surface moved by `outer` along the normals (top) and by `-inner` (bottom), each
    /// vertex less far where the full move would turn a triangle over: where the surface bends
    /// tighter than the move, the offset would fold through itself.
    pub fn offset(mesh: &TriMesh, normals: &[DVec3], outer: f64, inner: f64) -> Layers {
        Layers {
            top: unfolded_offset(mesh, normals, outer),
            bottom: unfolded_offset(mesh, normals, -inner),
        }
    }

    /// A shell's layers, `half` out and `half` in, as [`Layers::offset`] makes them, except where
    /// that leaves a vertex less than half the shell's thickness: both sides turned triangles
    /// over there, and the normals of those vertices are steadied ([`steadied_normals`]) before
    /// the offset. Only there: a tilted normal tilts a tile's side wall with it, and where the
    /// tube does not cover its acute edge, that edge is a wall thinner than any (R7.8, on the
    /// wheel, had 14 of them with every turned triangle's normals steadied). Moving what one side
    /// loses to the other side instead left such edges too (R4.7, R6.8, R9.4).
    pub fn shell(mesh: &TriMesh, normals: &[DVec3], half: f64) -> Layers {
        let n = mesh.positions.len();
        let top = unturned_reach(mesh, normals, vec![half; n]);
        let bottom = unturned_reach(mesh, normals, vec![-half; n]);
        let thinned: Vec<bool> = top.iter().zip(&bottom).map(|(t, b)| t - b < half).collect();
        if !thinned.contains(&true) {
            return Layers {
                top: moved(mesh, normals, &top),
                bottom: moved(mesh, normals, &bottom),
            };
        }
        let normals = &steadied_normals(mesh, normals, half, &thinned);
        Layers::offset(mesh, normals, half, half)
    }

    /// The layers with both moves halved at the corners of every tile triangle that crosses
    /// another of its tile, until no tile crosses itself ([`MOST_HALVINGS`] at most): where a
    /// map edge turns sharply, or the surface bends across it, the walls of a tile and its
    /// bottom can cross even where no triangle turns over and no two sheets come close.
    pub fn uncrossed(mut self, surface: &DecoratedSurface, tiles: &TileCuts) -> Layers {
        let mut faces: Vec<u32> = (0..surface.face_count() as u32).collect();
        for _ in 0..MOST_HALVINGS {
            let crossing: BTreeSet<u32> = faces
                .par_iter()
                .flat_map_iter(|&f| crossing_corners(tiles, &self, f))
                .collect();
            if crossing.is_empty() {
                break;
            }
            for &v in &crossing {
                let (v, p) = (v as usize, surface.mesh.positions[v as usize]);
                self.top[v] = (p + self.top[v]) / 2.0;
                self.bottom[v] = (p + self.bottom[v]) / 2.0;
            }
            // A tile is made of its face's vertices only: the others are as they were checked.
            faces = faces_at(surface, &crossing);
        }
        self
    }

    /// The layers of a painted print: the top on the surface, the bottom `inner` in as a skin
    /// of paint is ([`paint_offset`]), its tiles uncrossed ([`Layers::uncrossed`]).
    pub fn paint(
        surface: &DecoratedSurface,
        tiles: &TileCuts,
        normals: &[DVec3],
        inner: f64,
    ) -> Layers {
        let mesh = &surface.mesh;
        Layers {
            top: unfolded_offset(mesh, normals, 0.0),
            bottom: paint_offset(mesh, normals, -inner),
        }
        .uncrossed(surface, tiles)
    }

    /// The surface's triangles on the top layer.
    pub fn top_mesh(&self, mesh: &TriMesh) -> TriMesh {
        TriMesh {
            positions: self.top.clone(),
            triangles: mesh.triangles.clone(),
        }
    }

    /// The surface's triangles on the bottom layer.
    pub fn bottom_mesh(&self, mesh: &TriMesh) -> TriMesh {
        TriMesh {
            positions: self.bottom.clone(),
            triangles: mesh.triangles.clone(),
        }
    }
}

/// The faces with a triangle at one of the vertices, in order.
fn faces_at(surface: &DecoratedSurface, vertices: &BTreeSet<u32>) -> Vec<u32> {
    let at = surface.mesh.triangles.iter().enumerate();
    let faces: BTreeSet<u32> = at
        .filter(|(_, tri)| tri.iter().any(|v| vertices.contains(v)))
        .map(|(t, _)| surface.face_of_triangle[t])
        .collect();
    faces.into_iter().collect()
}

/// The surface vertices at the corners of the triangles of face `face`'s tile that cross
/// another triangle of it.
fn crossing_corners(tiles: &TileCuts, layers: &Layers, face: u32) -> Vec<u32> {
    let (mesh, source) = tiles.tile_with_sources(layers, face);
    let n = source.len();
    intersecting_pairs(&mesh)
        .into_iter()
        .flat_map(|(i, j)| [i, j])
        .flat_map(|t| mesh.triangles[t as usize].map(|k| source[k as usize % n]))
        .collect()
}

/// Whether a triangle of the mesh faces the other way with its corners moved to `layer`.
fn turned_over(mesh: &TriMesh, layer: &[DVec3], triangle: [u32; 3]) -> bool {
    let [a, b, c] = triangle.map(|v| mesh.positions[v as usize]);
    let [a2, b2, c2] = triangle.map(|v| layer[v as usize]);
    (b - a).cross(c - a).dot((b2 - a2).cross(c2 - a2)) <= 0.0
}

/// Halvings of a vertex's move before a layer is taken as it is.
const MOST_HALVINGS: usize = 12;

/// The mesh moved by `distance` along the normals, halving the move at the corners of every
/// triangle it turns over until none is.
fn unfolded_offset(mesh: &TriMesh, normals: &[DVec3], distance: f64) -> Vec<DVec3> {
    unturned(mesh, normals, vec![distance; mesh.positions.len()])
}

/// The mesh moved by `distance` as a skin of paint is: along normals that do not point through
/// the vertex's own triangles ([`facing_normals`]), each vertex at most [`MEDIAL_FRACTION`] of
/// its medial radius, so that neither two sheets of the layer cross nor a bend tighter than the
/// move folds through itself; then as [`unfolded_offset`]. The paint's depth matters to no
/// check, so it may thin where the surface is tight.
fn paint_offset(mesh: &TriMesh, normals: &[DVec3], distance: f64) -> Vec<DVec3> {
    if distance == 0.0 {
        return unfolded_offset(mesh, normals, distance);
    }
    let normals = &facing_normals(mesh, normals);
    let moves: Vec<DVec3> = normals.iter().map(|&n| n * distance).collect();
    let radii = medial_radii(mesh, &moves, distance.abs() / MEDIAL_FRACTION);
    // A vertex whose radius is the cap keeps the whole distance, bit for bit.
    let reach: Vec<f64> = radii
        .iter()
        .map(|&r| distance * (MEDIAL_FRACTION * r / distance.abs()).min(1.0))
        .collect();
    unturned(mesh, normals, reach)
}

/// The mesh moved by `reach` along the normals, vertex by vertex, halving the move at the
/// corners of every triangle it turns over until none is.
fn unturned(mesh: &TriMesh, normals: &[DVec3], reach: Vec<f64>) -> Vec<DVec3> {
    moved(mesh, normals, &unturned_reach(mesh, normals, reach))
}

/// Each vertex moved by its `reach` along its normal.
fn moved(mesh: &TriMesh, normals: &[DVec3], reach: &[f64]) -> Vec<DVec3> {
    mesh.positions
        .iter()
        .zip(normals)
        .zip(reach)
        .map(|((&p, &n), &d)| p + n * d)
        .collect()
}

/// The moves [`unturned`] makes: `reach`, halved at the corners of every triangle the move
/// turns over until none is ([`MOST_HALVINGS`] at most).
fn unturned_reach(mesh: &TriMesh, normals: &[DVec3], mut reach: Vec<f64>) -> Vec<f64> {
    if reach.iter().all(|&d| d == 0.0) {
        return reach;
    }
    let mut layer = moved(mesh, normals, &reach);
    for _ in 0..MOST_HALVINGS {
        let mut turned = vec![false; reach.len()];
        for &t in &mesh.triangles {
            if turned_over(mesh, &layer, t) {
                for v in t {
                    turned[v as usize] = true;
                }
            }
        }
        if !turned.contains(&true) {
            break;
        }
        for (r, &halve) in reach.iter_mut().zip(&turned) {
            if halve {
                *r /= 2.0;
            }
        }
        layer = moved(mesh, normals, &reach);
    }
    reach
}

/// The normals with those of `movable` vertices at the corners of every triangle that a move of
/// `half` either way turns over drawn toward the triangle's mean, round by round
/// ([`MOST_HALVINGS`] at most, the round that turns fewest over kept): corners that move alike
/// turn nothing over. The cut surface has slivers (R3.2′'s, 5.9 mm long and 0.05 mm high,
/// between corners whose normals differ by 26°) that a 1 mm move turns over one way and their
/// neighbours the other, so halving alone thinned both sides of its tiles at once, below the
/// 0.8 mm wall at 132 of its 2396 vertices (at 100 mm).
fn steadied_normals(mesh: &TriMesh, normals: &[DVec3], half: f64, movable: &[bool]) -> Vec<DVec3> {
    let n = mesh.positions.len();
    let mut normals = normals.to_vec();
    // Drawn together, neighbouring clusters can turn more over than before (on a torus moved
    // its whole size): the round that turns fewest over is kept.
    let mut best: Option<(usize, Vec<DVec3>)> = None;
    for _ in 0..=MOST_HALVINGS {
        let layers = [half, -half].map(|d| moved(mesh, &normals, &vec![d; n]));
        let mut pull = vec![DVec3::ZERO; n];
        let mut turned = 0;
        for &t in &mesh.triangles {
            if layers.iter().any(|layer| turned_over(mesh, layer, t)) {
                turned += 1;
                let mean: DVec3 = t.iter().map(|&v| normals[v as usize]).sum();
                for v in t {
                    pull[v as usize] += mean;
                }
            }
        }
        if best.as_ref().is_none_or(|(fewest, _)| turned < *fewest) {
            best = Some((turned, normals.clone()));
        }
        if turned == 0 {
            break;
        }
        let moving = normals.iter_mut().zip(pull).zip(movable);
        for ((normal, pull), _) in moving.filter(|(_, movable)| **movable) {
            // The normal keeps its length (normals are at the offset's scale) and is kept where
            // the pull cancels it.
            let steadied = (*normal + pull).normalize_or_zero();
            if pull != DVec3::ZERO && steadied != DVec3::ZERO {
                *normal = steadied * normal.length();
            }
        }
    }
    best.map_or(normals, |(_, normals)| normals)
}

/// The normals, each turned to its vertex's own triangles where it points through one of them
/// (n · facet ≤ 0): a normal smoothed over a fold of the surface tighter than its scale can
/// point back through the surface, and a layer moved along it crosses the surface at once,
/// whatever the distance. Where the triangles' own normal points through one of them too, the
/// vertex does not move (zero).
fn facing_normals(mesh: &TriMesh, normals: &[DVec3]) -> Vec<DVec3> {
    let own = mesh.vertex_normals();
    let mut facets: Vec<Vec<DVec3>> = vec![Vec::new(); mesh.positions.len()];
    for (tri, facet) in mesh.triangles.iter().zip(mesh.facets()) {
        for &v in tri {
            facets[v as usize].push(facet.normalize_or_zero());
        }
    }
    // A degenerate triangle (zero facet) has no side to cross.
    let faces = |n: DVec3, f: &[DVec3]| f.iter().all(|&x| x == DVec3::ZERO || n.dot(x) > 0.0);
    normals
        .iter()
        .zip(&own)
        .zip(&facets)
        .map(|((&n, &o), f)| {
            if faces(n, f) {
                n
            } else if faces(o, f) {
                o
            } else {
                DVec3::ZERO
            }
        })
        .collect()
}

/// How far a layer may move a vertex, as a fraction of its medial radius (see
/// [`medial_radii`]): where two sheets of the surface pass a gap g apart the radii are about
/// g/2, so the layers of both keep half the gap between them, and a bend of radius R, which an
/// offset by R folds, is offset by R/2 at most.
const MEDIAL_FRACTION: f64 = 0.5;

/// The mesh's triangles binned by their bounding boxes in a grid of cubes of side `cell`, as
/// (cell, triangle) sorted by cell.
fn triangle_grid(mesh: &TriMesh, cell: f64) -> Vec<([i32; 3], u32)> {
    let key = |x: DVec3| (x / cell).floor().as_ivec3().to_array();
    let mut grid = Vec::new();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let c = tri.map(|v| mesh.positions[v as usize]);
        let (lo, hi) = (key(c[0].min(c[1]).min(c[2])), key(c[0].max(c[1]).max(c[2])));
        for x in lo[0]..=hi[0] {
            for y in lo[1]..=hi[1] {
                grid.extend((lo[2]..=hi[2]).map(|z| ([x, y, z], t as u32)));
            }
        }
    }
    grid.sort_unstable();
    grid
}

/// For each vertex, the radius of the largest ball that touches the surface there on the side
/// it moves to (`moves`, each a vertex's full move) and holds no point of the surface that
/// faces back into it: no corner, nor the point nearest the vertex, of a triangle not at it
/// whose outward side looks along the move (another sheet, or the far wall of a bend tighter
/// than the move). Capped at `cap`: a point farther than 2·cap cannot bring the radius under
/// it, so only triangles that near are looked at, binned in a grid of that size.
fn medial_radii(mesh: &TriMesh, moves: &[DVec3], cap: f64) -> Vec<f64> {
    let cell = 2.0 * cap;
    let key = |x: DVec3| (x / cell).floor().as_ivec3().to_array();
    let grid = triangle_grid(mesh, cell);
    let facets = mesh.facets();
    (0..mesh.positions.len())
        .into_par_iter()
        .map_init(Vec::new, |near: &mut Vec<u32>, v| {
            let (p, u) = (mesh.positions[v], moves[v].normalize_or_zero());
            near.clear();
            let (lo, hi) = (key(p - cell), key(p + cell));
            for x in lo[0]..=hi[0] {
                for y in lo[1]..=hi[1] {
                    for z in lo[2]..=hi[2] {
                        let c = [x, y, z];
                        let start = grid.partition_point(|&(k, _)| k < c);
                        let here = grid[start..].iter().take_while(|&&(k, _)| k == c);
                        near.extend(here.map(|&(_, t)| t));
                    }
                }
            }
            near.sort_unstable();
            near.dedup();
            // The ball of radius r on p + u·r holds q when |q − p|² < 2r (q − p)·u.
            let radius = |q: DVec3| {
                let (d, s) = ((q - p).length_squared(), (q - p).dot(u));
                if s > 0.0 {
                    d / (2.0 * s)
                } else {
                    f64::INFINITY
                }
            };
            let mut r = cap;
            for &t in near.iter() {
                let tri = mesh.triangles[t as usize];
                // Only surface facing back across the move bounds the ball: the vertex's own
                // sheet faces away from it, and its points lean across a normal smoothed at a
                // coarser scale than the mesh (a sliver's corner a hair away gave radii of a
                // thousandth of the move, and tiles pinched that thin changed genus).
                if tri.contains(&(v as u32)) || facets[t as usize].dot(u) <= 0.0 {
                    continue;
                }
                let c = tri.map(|w| mesh.positions[w as usize]);
                let nearest = drain::closest_point_on_triangle(p, c);
                r = c
                    .iter()
                    .chain([&nearest])
                    .map(|&q| radius(q))
                    .fold(r, f64::min);
            }
            r
        })
        .collect()
}

/// Every map face's tile before it is placed between two layers, planned once per surface: a
/// tile's vertices and sides depend only on which triangles it holds and where the map's edges
/// cut, so every layer pair (each halving of [`Layers::uncrossed`], say) reuses them.
pub struct TileCuts {
    plans: Vec<TilePlan>,
}

/// One face's tile over its own vertices: their surface vertices, its triangles, and its
/// boundary sides (each a pair of tile vertices, in the face's triangle order).
struct TilePlan {
    source: Vec<u32>,
    triangles: Vec<[u32; 3]>,
    boundary: Vec<(u32, u32)>,
}

impl TileCuts {
    /// Plans the tile of every face: its triangles (in triangle order) cut along the mesh edges
    /// the map's edges run on.
    pub fn new(surface: &DecoratedSurface) -> TileCuts {
        let mut triangles_of_face = vec![Vec::new(); surface.face_count()];
        for (t, &f) in surface.face_of_triangle.iter().enumerate() {
            triangles_of_face[f as usize].push(t);
        }
        let cut: HashSet<(u32, u32)> = surface
            .edges
            .iter()
            .flat_map(|line| line.windows(2).map(|w| (w[0].min(w[1]), w[0].max(w[1]))))
            .collect();
        let plans = triangles_of_face
            .par_iter()
            .map(|tris| TilePlan::new(&surface.mesh, tris, &cut))
            .collect();
        TileCuts { plans }
    }

    /// The tile of one map face: its triangles cut out along the map's edges, between the
    /// layers' top and bottom (reversed), closed by side walls.
    pub fn tile(&self, layers: &Layers, face: u32) -> TriMesh {
        self.tile_with_sources(layers, face).0
    }

    /// The tile of one map face (see [`TileCuts::tile`]) with the surface vertex of each tile
    /// vertex: the first half of its vertices lie on the top layer, the second half on the
    /// bottom one.
    fn tile_with_sources(&self, layers: &Layers, face: u32) -> (TriMesh, &[u32]) {
        let plan = &self.plans[face as usize];
        let (source, n) = (&plan.source, plan.source.len() as u32);
        let mut out = TriMesh::default();
        out.positions
            .extend(source.iter().map(|&v| layers.top[v as usize]));
        out.positions
            .extend(source.iter().map(|&v| layers.bottom[v as usize]));
        for &[a, b, c] in &plan.triangles {
            out.triangles.push([a, b, c]);
            out.triangles.push([a + n, c + n, b + n]);
        }
        // Each side wall is split along the diagonal from the top of its end with the smaller
        // surface vertex to the bottom of the other, as the tile across it splits it: the two
        // walls then coincide, with no sliver between them where the wall is not flat.
        for &(u, v) in &plan.boundary {
            if source[u as usize] < source[v as usize] {
                out.triangles.push([v, u, v + n]);
                out.triangles.push([u, u + n, v + n]);
            } else {
                out.triangles.push([v, u, u + n]);
                out.triangles.push([v, u + n, v + n]);
            }
        }
        (out, source)
    }
}

impl TilePlan {
    /// The tile of the triangles `tris`: corners (local triangle k, corner c) are one tile
    /// vertex when joined across edges that are not cut.
    fn new(mesh: &TriMesh, tris: &[usize], cut: &HashSet<(u32, u32)>) -> TilePlan {
        let mut owner: HashMap<(u32, u32), (usize, usize)> = HashMap::new(); // directed edge → (k, c)
        for (k, &t) in tris.iter().enumerate() {
            let tri = mesh.triangles[t];
            for c in 0..3 {
                owner.insert((tri[c], tri[(c + 1) % 3]), (k, c));
            }
        }
        let mut uf = UnionFind::new(3 * tris.len());
        let mut boundary = Vec::new();
        // In triangle order, not the map's: the side walls come out in the same order every run.
        let corners = tris.iter().enumerate().flat_map(|(k, &t)| {
            let tri = mesh.triangles[t];
            (0..3).map(move |c| ((tri[c], tri[(c + 1) % 3]), (k, c)))
        });
        for ((u, v), (k, c)) in corners {
            let uncut = !cut.contains(&(u.min(v), u.max(v)));
            match owner.get(&(v, u)) {
                Some(&(k2, c2)) if uncut => {
                    // Triangle k runs u→v from corner c; triangle k2 runs v→u from corner c2.
                    uf.union(3 * k + c, 3 * k2 + (c2 + 1) % 3); // u
                    uf.union(3 * k + (c + 1) % 3, 3 * k2 + c2); // v
                }
                _ => boundary.push((k, c)),
            }
        }
        let mut index: HashMap<usize, u32> = HashMap::new();
        let mut source: Vec<u32> = Vec::new();
        let mut vertex = |corner: usize, uf: &mut UnionFind, k: usize, c: usize| {
            let root = uf.find(corner);
            *index.entry(root).or_insert_with(|| {
                source.push(mesh.triangles[tris[k]][c]);
                source.len() as u32 - 1
            })
        };
        let triangles: Vec<[u32; 3]> = (0..tris.len())
            .map(|k| [0, 1, 2].map(|c| vertex(3 * k + c, &mut uf, k, c)))
            .collect();
        let boundary = boundary
            .into_iter()
            .map(|(k, c)| (triangles[k][c], triangles[k][(c + 1) % 3]))
            .collect();
        TilePlan {
            source,
            triangles,
            boundary,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tube_is_a_closed_cylinder_of_the_right_volume() {
        let points: Vec<DVec3> = (0..=10).map(|i| DVec3::new(i as f64, 0.0, 0.0)).collect();
        let ups = vec![DVec3::Z; points.len()];
        let m = tube(&points, &ups, 0.5, 64);
        let c = m.check();
        assert!(c.is_closed_manifold(), "{c:?}");
        assert_eq!(c.genera(), vec![Some(0)]);
        let exact = std::f64::consts::PI * 0.25 * 10.0;
        assert!(
            c.volume > 0.0 && (c.volume - exact).abs() / exact < 0.01,
            "{}",
            c.volume
        );
    }

    /// A joint ball holds the end rings of its tube at every tessellation a profile allows: each
    /// ring point, in any direction, lies inside every face plane of the ball.
    #[test]
    fn joint_balls_cover_the_tube_ends_at_every_tessellation() {
        let r = 1.3;
        for segments in 6..=64 {
            let radius = r * JOINT_BALL / inscribed_fraction(segments);
            let ball = Manifold::sphere(DVec3::ZERO, radius, segments)
                .to_mesh()
                .mesh;
            let mut random = Lcg(segments as u64);
            for _ in 0..40 {
                let axis = random.direction();
                let (u, w) = axis.any_orthonormal_pair();
                for j in 0..segments {
                    let theta = TAU * j as f64 / segments as f64;
                    let point = (u * theta.cos() + w * theta.sin()) * r;
                    for t in 0..ball.triangles.len() {
                        let [a, b, c] = ball.corners(t);
                        let n = (b - a).cross(c - a).normalize();
                        assert!(
                            (point - a).dot(n) < 0.0,
                            "{segments} segments: a ring point lies outside face {t}"
                        );
                    }
                }
            }
        }
    }

    /// The tubes swept between joints never cut through themselves, along random lines turning
    /// by up to 80° at samples half a radius apart (the edge polylines cross mesh triangles in
    /// such kinks).
    #[test]
    fn swept_stretches_never_cut_through_themselves() {
        let r = 1.0;
        let mut random = Lcg(7);
        for line in 0..60 {
            // The up vector turns with the heading, as a surface normal does along a curve on it.
            let (mut points, mut ups) = (vec![DVec3::ZERO], vec![DVec3::Z]);
            let (mut heading, mut up) = (DVec3::X, DVec3::Z);
            for _ in 0..40 {
                let turn = random.unit() * 80f64.to_radians();
                let side = heading.any_orthonormal_pair();
                let spin = random.unit() * TAU;
                let axis = side.0 * spin.cos() + side.1 * spin.sin();
                let rotation = glam::DQuat::from_axis_angle(axis, turn);
                (heading, up) = (rotation * heading, rotation * up);
                let step = 0.3 + random.unit();
                points.push(points[points.len() - 1] + heading * step);
                ups.push(up);
            }
            let (points, ups) = centre_line(&points, &ups, r);
            for (from, to, _) in sweeps(&points, 0.0) {
                let mesh = tube(&points[from..=to], &ups[from..=to], r, 16);
                let crossings = crate::mesh::inspect::self_intersections(&mesh);
                assert_eq!(crossings, 0, "line {line}, samples {from}..={to}");
            }
        }
    }

    /// A small seeded generator for the property tests above.
    struct Lcg(u64);

    impl Lcg {
        fn unit(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }

        fn direction(&mut self) -> DVec3 {
            loop {
                let v = DVec3::new(self.unit(), self.unit(), self.unit()) * 2.0 - DVec3::ONE;
                if v.length_squared() > 0.01 && v.length_squared() <= 1.0 {
                    return v.normalize();
                }
            }
        }
    }

    #[test]
    fn tiles_are_closed_balls() {
        let s = DecoratedSurface::cube(3);
        let layers = Layers::offset(&s.mesh, &s.mesh.vertex_normals(), 0.05, 0.05);
        for f in 0..6 {
            let c = TileCuts::new(&s).tile(&layers, f).check();
            assert!(c.is_closed_manifold(), "{c:?}");
            assert_eq!(c.genera(), vec![Some(0)]);
            assert!(c.volume > 0.0);
        }
    }

    /// The genus-0 and genus-1 surfaces the fabrication tests print, at several subdivisions.
    fn small_surfaces() -> Vec<DecoratedSurface> {
        let mut out: Vec<DecoratedSurface> = (1..=4).map(DecoratedSurface::cube).collect();
        out.extend((1..=6).map(|b| DecoratedSurface::for_map(&format!("T44-{b}-0"), 3).unwrap()));
        out
    }

    /// Over the small surfaces at sizes from 5 to 80 mm: a painted
    /// print's balls keep the style's radius where their nearest vertex is far, shrink where it
    /// is near and then never meet another ball or reach an edge not at their vertex unless held
    /// at the floor (twice the paint's depth, `min_feature`); a framed print's balls all have
    /// the profile's radius. Some balls shrink, some keep it.
    #[test]
    fn painted_balls_shrink_to_stay_apart_and_framed_balls_keep_their_radius() {
        let profile = Profile::load("fdm-0.4mm").unwrap();
        let (mut shrunk, mut kept) = (0, 0);
        for mut surface in small_surfaces() {
            let size = longest_side(&surface.mesh);
            for mm in [5.0, 20.0, 80.0] {
                surface.mesh.transform(mm / size, DVec3::ZERO);
                let at = |i: usize| surface.mesh.positions[surface.vertices[i] as usize];
                for style in [Style::Shell, Style::Wire] {
                    let reach = Reach::of(style, &profile);
                    let radii = ball_radii(&surface, style, &reach, &profile);
                    assert!(radii.iter().all(|&r| r == reach.r_ball));
                }
                let reach = Reach::of(Style::Painted, &profile);
                let floor = (2.0 * reach.inward).max(profile.limits.min_feature);
                let radii = ball_radii(&surface, Style::Painted, &reach, &profile);
                for (i, &r) in radii.iter().enumerate() {
                    assert!(r <= reach.r_ball && r >= floor.min(reach.r_ball), "{r}");
                    if r == reach.r_ball {
                        kept += 1;
                    } else {
                        shrunk += 1;
                    }
                    for (j, &q) in radii.iter().enumerate().skip(i + 1) {
                        let apart = (at(i) - at(j)).length();
                        assert!(
                            r + q < apart || r == floor || q == floor,
                            "{r} + {q} ≥ {apart}"
                        );
                    }
                    // Nor does it reach an edge that does not end at its vertex.
                    let v = surface.vertices[i];
                    let others = surface
                        .edges
                        .iter()
                        .filter(|e| e[0] != v && e[e.len() - 1] != v);
                    for &w in others.flatten() {
                        let apart = (surface.mesh.positions[w as usize] - at(i)).length();
                        assert!(r < apart || r == floor, "{r} reaches an edge {apart} away");
                    }
                }
                surface.mesh.transform(size / mm, DVec3::ZERO);
            }
        }
        assert!(shrunk > 0 && kept > 0, "shrunk {shrunk}, kept {kept}");
    }

    /// A painted ball keeps off the edge across its face: a flat triangular face whose apex is
    /// `h` mm from the opposite edge's middle and 5 mm or more from the other vertices, at
    /// heights from 0.5 to 4 mm. Its ball is under h (or held at the floor), though its nearest
    /// vertex alone would let it have the tube's radius.
    #[test]
    fn a_painted_ball_keeps_off_the_edge_across_its_face() {
        let profile = Profile::load("fdm-0.4mm").unwrap();
        let reach = Reach::of(Style::Painted, &profile);
        let floor = (2.0 * reach.inward).max(profile.limits.min_feature);
        for h in [0.5, 1.0, 2.0, 3.0, 4.0] {
            let positions = [[0.0, 0.0], [10.0, 0.0], [5.0, h], [5.0, 0.0]]
                .map(|[x, y]| DVec3::new(x, y, 0.0))
                .to_vec();
            let surface = DecoratedSurface {
                name: "a thin face".into(),
                genus: 0,
                p: 3,
                q: 2,
                mesh: TriMesh::new(positions, vec![[0, 3, 2], [3, 1, 2]]),
                face_of_triangle: vec![0, 0],
                colour_of_triangle: vec![0, 0],
                palette: Vec::new(),
                edges: vec![vec![0, 3, 1], vec![1, 2], vec![2, 0]],
                vertices: vec![0, 1, 2],
            };
            let apex = ball_radii(&surface, Style::Painted, &reach, &profile)[2];
            assert!(
                apex < h || apex == floor,
                "a ball of {apex} mm, {h} mm from an edge"
            );
            assert!(
                apex < reach.r_ball || h > reach.r_ball / BALL_SHARE,
                "{apex} at {h}"
            );
        }
    }

    fn longest_side(mesh: &TriMesh) -> f64 {
        let size = mesh.bounding_box().unwrap().size();
        size.into_iter().fold(0.0, f64::max)
    }

    /// Moved inward up to twice as far as the cube's faces are from its centre, or outward, no
    /// offset layer turns a triangle over (the flat faces' vertices next to a corner, moved the
    /// whole way, would cross the centre); a move small against the surface keeps its length.
    #[test]
    fn offset_layers_turn_no_triangle_over() {
        for surface in small_surfaces() {
            let (mesh, size) = (&surface.mesh, longest_side(&surface.mesh));
            let normals = mesh.vertex_normals();
            for fraction in [-1.0, -0.3, -0.01, 0.01, 0.3] {
                let layer = unfolded_offset(mesh, &normals, fraction * size);
                for (t, &tri) in mesh.triangles.iter().enumerate() {
                    assert!(
                        !turned_over(mesh, &layer, tri),
                        "{} at {fraction} of its size: triangle {t} turned over",
                        surface.name
                    );
                }
            }
            let small = 1e-3 * size;
            let layer = unfolded_offset(mesh, &normals, -small);
            for ((p, q), n) in mesh.positions.iter().zip(&layer).zip(&normals) {
                assert!(
                    ((*q - *p) + *n * small).length() < 1e-12 * size,
                    "{}",
                    surface.name
                );
            }
        }
    }

    /// Steadied for a shell of half thickness up to the surface's size, on cubes and tori, the
    /// normals stay unit, turn no more triangles over at the full move either way than before,
    /// move only where they may, and are the normals themselves where nothing turned over.
    #[test]
    fn steadied_normals_turn_fewer_triangles_over() {
        for surface in small_surfaces() {
            let (mesh, size) = (&surface.mesh, longest_side(&surface.mesh));
            let normals = mesh.vertex_normals();
            let n = mesh.positions.len();
            let movable: Vec<bool> = (0..n).map(|v| v % 3 != 0).collect();
            for fraction in [0.01, 0.3, 1.0] {
                let half = fraction * size;
                let turned = |normals: &[DVec3]| {
                    let layers = [half, -half].map(|d| moved(mesh, normals, &vec![d; n]));
                    let over = |t: &&[u32; 3]| layers.iter().any(|l| turned_over(mesh, l, **t));
                    mesh.triangles.iter().filter(over).count()
                };
                let steadied = steadied_normals(mesh, &normals, half, &movable);
                let (before, after) = (turned(&normals), turned(&steadied));
                assert!(
                    after <= before,
                    "{} at {fraction}: {before} → {after}",
                    surface.name
                );
                if before == 0 {
                    assert_eq!(steadied, normals, "{}", surface.name);
                }
                for v in 0..n {
                    assert!(
                        (steadied[v].length() - 1.0).abs() < 1e-12,
                        "{}",
                        surface.name
                    );
                    assert!(
                        movable[v] || steadied[v] == normals[v],
                        "{} {v}",
                        surface.name
                    );
                }
            }
        }
    }

    /// A shell on cubes and tori, of half thickness up to the surface's size: its layers turn no
    /// triangle over, it is the plain offset wherever that thins no vertex below half the
    /// thickness, and it leaves no more such vertices than the plain offset does.
    #[test]
    fn shell_layers_thin_no_more_vertices_than_the_plain_offset() {
        let mut thinned_somewhere = 0;
        for surface in small_surfaces() {
            let (mesh, size) = (&surface.mesh, longest_side(&surface.mesh));
            let normals = mesh.vertex_normals();
            for fraction in [0.01, 0.1, 0.3, 1.0] {
                let half = fraction * size;
                let (shell, plain) = (
                    Layers::shell(mesh, &normals, half),
                    Layers::offset(mesh, &normals, half, half),
                );
                let thin = |l: &Layers| {
                    let thick = |v: usize| (l.top[v] - l.bottom[v]).length();
                    (0..mesh.positions.len())
                        .filter(|&v| thick(v) < half)
                        .count()
                };
                for layer in [&shell.top, &shell.bottom] {
                    let turned = mesh
                        .triangles
                        .iter()
                        .filter(|&&t| turned_over(mesh, layer, t));
                    assert_eq!(turned.count(), 0, "{} at {fraction}", surface.name);
                }
                let (was, is) = (thin(&plain), thin(&shell));
                assert!(is <= was, "{} at {fraction}: {was} → {is}", surface.name);
                if was == 0 {
                    assert_eq!(shell.top, plain.top, "{} at {fraction}", surface.name);
                    assert_eq!(shell.bottom, plain.bottom, "{} at {fraction}", surface.name);
                }
                thinned_somewhere += was;
            }
        }
        assert!(
            thinned_somewhere > 0,
            "no plain offset thinned a vertex: nothing was tested"
        );
    }

    /// A closed slab [0, 10]² × [0, g]: top and bottom an n × n grid of squares, the sides one
    /// strip each, outward facing. Vertex k·(n+1)² + (n+1)·j + i is (i, j) on the bottom (k = 0)
    /// or the top (k = 1).
    fn thin_slab(n: u32, g: f64) -> TriMesh {
        let side = n + 1;
        let at = |k: u32, i: u32, j: u32| k * side * side + side * j + i;
        let mut mesh = TriMesh::default();
        for k in 0..2 {
            for j in 0..side {
                for i in 0..side {
                    let step = 10.0 / n as f64;
                    mesh.positions
                        .push(DVec3::new(i as f64 * step, j as f64 * step, k as f64 * g));
                }
            }
        }
        for j in 0..n {
            for i in 0..n {
                let [a, b, c, d] = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
                let t = |(x, y): (u32, u32)| at(1, x, y);
                let u = |(x, y): (u32, u32)| at(0, x, y);
                mesh.triangles
                    .extend([[t(a), t(b), t(c)], [t(a), t(c), t(d)]]);
                mesh.triangles
                    .extend([[u(a), u(c), u(b)], [u(a), u(d), u(c)]]);
            }
        }
        // The boundary loop, counter-clockwise seen from above.
        let mut ring: Vec<(u32, u32)> = (0..n).map(|i| (i, 0)).collect();
        ring.extend((0..n).map(|j| (n, j)));
        ring.extend((0..n).map(|i| (n - i, n)));
        ring.extend((0..n).map(|j| (0, n - j)));
        for (k, &(ui, uj)) in ring.iter().enumerate() {
            let (vi, vj) = ring[(k + 1) % ring.len()];
            let (ub, vb, ut, vt) = (at(0, ui, uj), at(0, vi, vj), at(1, ui, uj), at(1, vi, vj));
            mesh.triangles.extend([[ub, vb, vt], [ub, vt, ut]]);
        }
        mesh
    }

    /// Painted inward four times as far as a slab is thick, the layer keeps the slab's two sheets
    /// apart (each moves at most a quarter of the way), stays inside it and crosses nowhere: a
    /// move as far as asked, or halved only where a triangle turns over, puts the top sheet
    /// below the bottom one.
    #[test]
    fn offset_layers_of_close_sheets_do_not_cross() {
        let (n, g) = (20, 0.1);
        let mesh = thin_slab(n, g);
        let layer = paint_offset(&mesh, &mesh.vertex_normals(), -4.0 * g);
        let sheet = |k: u32| k * (n + 1) * (n + 1)..(k + 1) * (n + 1) * (n + 1);
        let lowest_top = sheet(1)
            .map(|v| layer[v as usize].z)
            .fold(f64::INFINITY, f64::min);
        let highest_bottom = sheet(0).map(|v| layer[v as usize].z).fold(0.0, f64::max);
        assert!(
            lowest_top > highest_bottom,
            "{lowest_top} ≤ {highest_bottom}"
        );
        let slack = 1e-12;
        for p in &layer {
            let inside = p.cmpge(DVec3::splat(-slack)).all()
                && p.cmple(DVec3::new(10.0, 10.0, g) + slack).all();
            assert!(inside, "{p} is outside the slab");
        }
        let moved = TriMesh {
            positions: layer,
            triangles: mesh.triangles.clone(),
        };
        assert_eq!(crate::mesh::inspect::self_intersections(&moved), 0);
    }

    /// The mesh with some edges split a hair (`hair`) from their smaller end, no two in one
    /// triangle: slivers as cutting a surface along the map's edges leaves them.
    fn with_slivers(mesh: &TriMesh, hair: f64) -> TriMesh {
        let mut out = mesh.clone();
        let mut owner: HashMap<(u32, u32), usize> = HashMap::new();
        for (t, tri) in mesh.triangles.iter().enumerate() {
            for c in 0..3 {
                owner.insert((tri[c], tri[(c + 1) % 3]), t);
            }
        }
        let mut used = vec![false; mesh.triangles.len()];
        for t in 0..mesh.triangles.len() {
            let [a, b, _] = mesh.triangles[t];
            let Some(&t2) = owner.get(&(b, a)) else {
                continue;
            };
            if used[t] || used[t2] {
                continue;
            }
            (used[t], used[t2]) = (true, true);
            let (near, far) = (a.min(b), a.max(b));
            let (p, w) = (mesh.positions[near as usize], mesh.positions[far as usize]);
            let q = out.positions.len() as u32;
            out.positions.push(p + (w - p).normalize() * hair);
            // Each triangle of the edge becomes two, with q on the edge.
            for k in [t, t2] {
                let tri = out.triangles[k];
                let c = (0..3)
                    .find(|&c| [a, b].contains(&tri[c]) && [a, b].contains(&tri[(c + 1) % 3]))
                    .unwrap();
                let (u, v, x) = (tri[c], tri[(c + 1) % 3], tri[(c + 2) % 3]);
                out.triangles[k] = [u, q, x];
                out.triangles.push([q, v, x]);
            }
        }
        out
    }

    /// On smooth surfaces of one sheet cut with slivers, the paint keeps its whole depth at
    /// every vertex the plain offset moves the whole way: only surface facing back into the
    /// paint's side bounds it. Counted, the corner of a sliver a hair away, leaning across the
    /// normal smoothed at the offset's scale, cut the depth to a thousandth (R7.1 at the preview
    /// scale), and tiles pinched that thin changed genus.
    #[test]
    fn paint_keeps_its_depth_on_one_smooth_sheet() {
        for surface in small_surfaces() {
            let size = longest_side(&surface.mesh);
            let mesh = &with_slivers(&surface.mesh, 1e-4 * size);
            let normals = mesh.normals_at_scale(0.1 * size);
            for fraction in [0.005, 0.02] {
                let depth = fraction * size;
                let plain = unfolded_offset(mesh, &normals, -depth);
                let paint = paint_offset(mesh, &normals, -depth);
                let full = |layer: &[DVec3], v: usize| {
                    ((layer[v] - mesh.positions[v]).length() - depth).abs() < 1e-9 * size
                };
                let short: Vec<usize> = (0..mesh.positions.len())
                    .filter(|&v| full(&plain, v) && !full(&paint, v))
                    .collect();
                assert!(
                    short.is_empty(),
                    "{} at {fraction} of its size: {} of {} vertices painted short, first {:?}",
                    surface.name,
                    short.len(),
                    mesh.positions.len(),
                    short.first()
                );
            }
        }
    }

    /// Tiles and core fill the surface exactly: the side walls of two neighbouring tiles, split
    /// alike, coincide even where they are not flat (the surface's normals twist along an edge),
    /// so their volumes add up to what the surface encloses.
    #[test]
    fn tiles_and_core_fill_the_surface() {
        for surface in small_surfaces() {
            let (mesh, size) = (&surface.mesh, longest_side(&surface.mesh));
            let normals = mesh.normals_at_scale(0.05 * size);
            let layers = Layers::offset(mesh, &normals, 0.0, 0.03 * size);
            let faces = surface.face_of_triangle.iter().max().map_or(0, |&f| f + 1);
            let cuts = TileCuts::new(&surface);
            let tiles: f64 = (0..faces).map(|f| cuts.tile(&layers, f).volume()).sum();
            let whole = mesh.volume();
            let parts = tiles + layers.bottom_mesh(mesh).volume();
            assert!(
                (parts - whole).abs() < 1e-12 * size.powi(3),
                "{}: tiles and core {parts}, surface {whole}",
                surface.name
            );
        }
    }
}
