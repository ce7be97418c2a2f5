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

// The sheet layout's animation as one glTF 2.0 file (MATH.md §8.4): the sheet mesh with the flat
// sheet as its base, one morph target per frame (its displacement from the flat sheet) and one
// animation of the morph weights, frame k at times[k] seconds, linear between them; a front and a
// back primitive with their own paper materials (each single-sided, so each side shows its own
// colour), and, with `creaseLines`, the creases as a line primitive morphing with them.
std::string writeSheetAnimation(const SheetTriangulation& sheet,
                                const std::vector<SheetPlacement>& frames,
                                const std::vector<double>& times,
                                const std::vector<std::string>& frameTitles,
                                const MeshHeader& header, bool binary, bool creaseLines);

// The files a series writes: `path` itself for one frame; otherwise `stem-FFFF.ext` next to it,
// numbered by the frames' positions in the motion (zero-padded to the motion's width).
std::vector<std::filesystem::path> seriesPaths(const std::filesystem::path& path,
                                               const std::vector<int>& frames, int frameCount);

// What a mesh export writes beyond the frames: the paper's thickness for a closed solid, and the
// glTF animation's frame rate and crease lines.
struct MeshExportSettings {
    double thickness = 0.0;  // [mm]; > 0 (sheet layout): each frame's sheet thickened
    double framesPerSecond = 24.0;
    bool creaseLines = true;
};

// Writes every frame `options` selects (atomically, one file each) and returns the paths. In the
// sheet layout a glTF or GLB holds them all as one animation (writeSheetAnimation) instead.
// Throws like collectExportFrames, and Error when a file cannot be written.
std::vector<std::filesystem::path> exportMeshFiles(const Project& project,
                                                   const ExportOptions& options, MeshFormat format,
                                                   const std::filesystem::path& path,
                                                   const MeshExportSettings& settings = {});

}  // namespace rotafold
