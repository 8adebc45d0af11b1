//! Every tolerance of the library in one place, each with why it has its size, as spade keeps
//! the error bounds of its predicates together.
//!
//! Two scales meet here. Points of the hyperbolic plane live in the unit disk (Poincaré or
//! Klein), where doubles resolve about 1e-16 and a point reached by a walk of a few hundred
//! isometry products carries about 1e-13. 3D positions are in model units (a surface of size
//! about 1) or, for prints, in millimetres (about 100). A tolerance says which it is for.
//!
//! Keys: a point or length is rounded to an integer grid to be found again in a hash. The grid
//! must be coarser than the drift of one point reached two ways and finer than the distance
//! between two points that differ.

// ---- The unit disk: equality and sides -------------------------------------------------------

/// A length, area or coefficient of unit size below this is zero but for rounding: about 5000
/// ulps of 1, above the drift of a walk (1e-13) and far below any length of a tiling.
pub const ROUNDING: f64 = 1e-12;

/// A coefficient that is zero in exact arithmetic (β of a rotation about the origin, the area of
/// a polygon cut down to a segment) comes out within about 100 ulps of it.
pub const EXACT_ZERO: f64 = 1e-14;

/// A point this close to a mirror of the fundamental triangle is on it: reflecting it again
/// would flip it between two triangles forever, and the drift of a located point is 1e-13.
pub const MIRROR_SIDE: f64 = 1e-13;

/// Two isometries of a tiling are one when their coefficients agree this closely: products of a
/// few hundred generators drift by about 1e-12, two elements of a tiling within the search
/// radius differ by more than 1e-4.
pub const SAME_ISOMETRY: f64 = 1e-7;

/// A plane model's side pairing found again after a walk around the boundary of the model (a
/// longer walk than the search's, so a looser match; still far below 1e-4).
pub const SAME_PAIRING: f64 = 1e-6;

/// Relative margin of "strictly inside" a convex polygon of the Klein disk: a point on a side
/// within rounding is not inside, so random points are kept off the boundary.
pub const STRICT_MARGIN: f64 = 1e-9;

/// Radii are sums of steps of 1 (3.5, 4.5, …) compared with a farthest radius: a sum that
/// should equal the bound must not exceed it by rounding.
pub const RADIUS_SLACK: f64 = 1e-9;

// ---- The unit disk: hash keys ----------------------------------------------------------------

/// Grid of the corners of a tiling (disk coordinates): one corner reached from two triangles
/// differs by about 1e-13, two corners by more than 1e-3.
pub const CORNER_KEY: f64 = 1e9;

/// Grid of the points inside a piece of the mapping (disk coordinates): the same point computed
/// in two neighbouring pieces agrees to about 1e-10.
pub const PIECE_POINT_KEY: f64 = 1e8;

/// Grid of a point's parameter along a target mesh edge: the two pieces that cut an edge find
/// its crossing to about 1e-9 of the edge.
pub const EDGE_PARAMETER_KEY: f64 = 1e7;

/// Grid of the hyperbolic lengths that tell alignments apart: images of one alignment under the
/// map's symmetries agree to about 1e-9, different placements differ by more than 1e-3.
pub const LENGTH_KEY: f64 = 1e6;

// ---- Cutting the target mesh along the map ---------------------------------------------------

/// A segment shorter than this has no direction; a point within it of a segment's line lies on
/// the line (the cut's own points are computed to about 1e-12).
pub const SPLIT_EPS: f64 = 1e-9;

/// Two pieces' readings of one crossing of a triangle side differ by far less than this.
pub const SIDE_GAP: f64 = 1e-7;

/// Parameter slack at a segment's ends: a point a little past an end still lies on it.
pub const SEGMENT_END: f64 = 1e-7;

/// Distance (over the segment's length) within which a point lies on a segment, and within
/// which a point is a face's corner.
pub const ON_SEGMENT: f64 = 1e-8;

/// A face centre found again in the face cache (disk coordinates, computed along one walk and
/// then another).
pub const SAME_FACE_CENTRE: f64 = 2e-8;

/// Relative slack on two bounding disks' radii: disks that touch within rounding may meet.
pub const BOUND_SLACK: f64 = 1e-6;

/// Hyperbolic distance added to a triangle's diameter so that neighbours whose centres lie at
/// exactly that distance are found; small against a triangle (about 0.1 and more).
pub const NEIGHBOUR_REACH: f64 = 1e-3;

/// A triangle of the target mesh is covered when its pieces' areas sum to this fraction of its
/// own (the sum is over up to a dozen clipped pieces).
pub const COVERED: f64 = 1e-9;

// ---- Layouts in the Klein disk ---------------------------------------------------------------

/// The Tutte embedding has converged when no vertex moved more than 1e-13 (squared: 1e-26) in
/// a sweep: the drift of a walk, so further sweeps change nothing that is kept.
pub const TUTTE_CONVERGED: f64 = 1e-26;

/// The periodic smoothing stops when no vertex moves more than this in a sweep: well below
/// what the 3D layout shows, and reached in a few hundred sweeps.
pub const SMOOTHING_CONVERGED: f64 = 1e-10;

/// Layout scores within this relative difference are equal: symmetric images of one layout
/// differ in the last digits of their clearance.
pub const SAME_SCORE: f64 = 1e-6;

// ---- 3D meshes and prints --------------------------------------------------------------------

/// A tetrahedron whose volume is this small relative to its edge lengths' product is flat:
/// its orientation would be noise (vertices to 1e-13 of a unit mesh).
pub const COPLANAR: f64 = 1e-10;

/// A wall-thickness ray starts this far inside its triangle (relative to the mesh's size) so
/// that it does not hit the triangle it starts from.
pub const RAY_START: f64 = 1e-7;

/// A wall counts as thinner than the limit only below it by more than rounding (relative).
pub const THIN_WALL: f64 = 1e-6;

/// Colour bodies overlap when Σ body volumes − union volume exceeds this fraction of the
/// union's volume: Manifold's booleans keep volumes to about 1e-8 relative.
pub const OVERLAP: f64 = 1e-5;

/// A segment whose squared length is below this is a point (model units or mm: real edges are
/// at least 1e-6 long, squared 1e-12).
pub const DEGENERATE_SEGMENT: f64 = 1e-18;

/// An embedding's linear part is the identity within this (entries of unit size after a
/// product of a few reflections).
pub const SAME_MATRIX: f64 = 1e-9;

/// The preview camera's smallest radius, in the mesh's units: keeps an empty or one-point mesh
/// drawable.
pub const SMALLEST_VIEW: f64 = 1e-9;

/// Three points are collinear in a picture when the turn between them is this small relative
/// to their chord squared; a geodesic arc of a radius above [`STRAIGHT_ARC`] half-widths is
/// drawn straight.
pub const COLLINEAR: f64 = 1e-9;

/// See [`COLLINEAR`]: radii of arcs beyond this many half-widths of the picture.
pub const STRAIGHT_ARC: f64 = 1e5;

/// The largest scale a print is grown to while it is smaller than its size: a bound on the
/// doubling, far beyond any surface that is not a point.
pub const LARGEST_SCALE: f64 = 1e12;

/// A positive floor for a sum or length that divides: keeps 0/0 out of degenerate input, far
/// below any value a real one takes.
pub const DIVISOR_FLOOR: f64 = 1e-300;
