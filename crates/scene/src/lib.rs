//! Scene folders, OBJ/MTL loading and mesh building for scenery3d.
//!
//! A scene folder is what Stellarium's Scenery3d plugin reads: a `scenery3d.ini`
//! ([`scene_info`]), an OBJ model with MTL materials and textures ([`obj`], [`mtl`],
//! [`material`], [`texture`]), optionally a separate ground model for walking
//! ([`heightmap`]) and stored views ([`viewpoints`]). [`scene::load_scene`] turns one into a
//! [`scene::Scene`] in the world frame of CONVENTIONS.md ([`coords`]). Nothing here touches a
//! GPU; nothing here writes into a scene folder.
//!
//! For exact shadows on the CPU, [`bvh`] is a binned-SAH bounding volume hierarchy over the
//! triangles (closest-hit and shadow rays, watertight), and [`light_visibility`] builds one
//! over a scene's shadow-casting materials at a date and answers how much of the Sun's or the
//! Moon's disc a point sees (with alpha-tested holes): the reference for the GPU shadow maps.

pub mod aabb;
pub mod albedo;
pub mod angle;
pub mod builtin;
pub mod bvh;
pub mod cluster;
pub mod coords;
pub mod dem;
pub mod diag;
pub mod discover;
pub mod gltf_model;
pub mod heightmap;
pub mod horizon_line;
pub mod ini;
pub mod landscape;
pub mod light_visibility;
pub mod material;
pub mod mesh;
pub mod model_file;
pub mod mtl;
pub mod number;
pub mod obj;
pub mod ply;
pub mod scene;
pub mod scene_info;
pub mod source;
pub mod tangents;
#[cfg(test)]
mod test_rng;
pub mod text;
pub mod texture;
pub mod viewpoints;

pub use diag::{Diagnostic, Error, Result, Warnings};
pub use scene::{load_description, load_info, load_scene, LoadOptions, Scene, SceneSource};
