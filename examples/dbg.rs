use regmap::decorated::DecoratedSurface;
use regmap::fabricate::bodies::fabricate;
use regmap::fabricate::profile::{Profile, Style};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut profile = Profile::load(&args[1]).unwrap();
    if let Some(s) = args.get(3) { profile.tessellation.circle_segments = s.parse().unwrap(); }
    if let Some(s) = args.get(4) { profile.tessellation.face_subdivision = s.parse().unwrap(); }
    let s = DecoratedSurface::for_map(&args[2], profile.tessellation.face_subdivision).unwrap();
    let f = fabricate(&s, &profile, Some(Style::Shell)).unwrap();
    for b in f.bodies.iter().chain([&f.union]) {
        let c = b.mesh.check();
        println!("{} tris {} comps {}: deg {}", b.name, c.triangles, c.components.len(), c.degenerate_triangles);
        for k in c.components.iter().take(3) { println!("   tris {} genus {:?} vol {:.4}", k.triangles, k.genus, k.volume); }
    }
    let u = &f.union.mesh;
    let c = u.check();
    let _ = c; tiny(u);
}
pub fn tiny(u: &regmap::fabricate::mesh::TriMesh) {
    use regmap::fabricate::mesh::UnionFind;
    let mut uf = UnionFind::new(u.positions.len());
    for t in &u.triangles { uf.union(t[0] as usize, t[1] as usize); uf.union(t[0] as usize, t[2] as usize); }
    let mut groups: std::collections::HashMap<usize, Vec<usize>> = Default::default();
    for (k, t) in u.triangles.iter().enumerate() { groups.entry(uf.find(t[0] as usize)).or_default().push(k); }
    for g in groups.values().filter(|g| g.len() <= 4).take(3) {
        for &k in g { println!("  {:?}", u.corners(k)); }
        println!();
    }
}
