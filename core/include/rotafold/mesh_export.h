#pragma once
// Folded states as 3D meshes for other tools (Blender, MeshLab, slicers, viewers): Wavefront OBJ,
// PLY, binary STL and glTF 2.0 (.gltf with the buffer embedded, or .glb), one file per frame.
// docs/user-guide/12-file-format.md, "Meshes".

#include <filesystem>
#include <string>
#include <vector>

#include "rotafold/export_frames.h"

namespace rotafold {

enum class MeshFormat { Obj, Ply, Stl, Gltf, Glb };

// "obj", "ply", "stl", "gltf", "glb" (a file extension with or without the dot, any case).
// Throws InvalidInputError listing the accepted names.
MeshFormat meshFormatFromName(std::string name);
const char* meshFormatExtension(MeshFormat format);  // ".obj", …

struct MeshHeader {
    std::string creator = "Rotafold";
    std::string title;       // the project's
    std::string frameTitle;  // the key frame's name or "frame F"
    int frame = 0;
};

// The file's bytes. Every format holds all N segments posed (units mm; glTF's scene is scaled to
// metres and turned Y-up as its spec asks, the accessors stay in mm):
// - OBJ: one group per segment, one normal per face, texture coordinates mapping the flat sheet
//   (u, v in [0, 1] over the sheet's bounding square, so a picture of the crease pattern maps).
// - PLY (binary little-endian): float x y z, texture_u texture_v and the segment per vertex;
//   faces as polygons with their segment.
// - STL (binary): the triangles with their normals.
// - glTF: a node and a mesh per segment (POSITION, TEXCOORD_0, triangle indices; no NORMAL, so
//   that viewers shade each facet flat as the spec asks), a two-sided paper material.
std::string writeMesh(const SheetMesh& mesh, MeshFormat format, const MeshHeader& header);

// The files a series writes: `path` itself for one frame; otherwise `stem-FFFF.ext` next to it,
// numbered by the frames' positions in the motion (zero-padded to the motion's width).
std::vector<std::filesystem::path> seriesPaths(const std::filesystem::path& path,
                                               const std::vector<int>& frames, int frameCount);

// Writes every frame `options` selects (atomically, one file each) and returns the paths.
// Throws like collectExportFrames, and Error when a file cannot be written.
std::vector<std::filesystem::path> exportMeshFiles(const Project& project,
                                                   const ExportOptions& options, MeshFormat format,
                                                   const std::filesystem::path& path);

}  // namespace rotafold
