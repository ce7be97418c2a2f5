#include "rotafold/mesh_export.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rotafold/atomic_file.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"

namespace rotafold {

namespace {

static_assert(std::endian::native == std::endian::little,
              "the binary mesh writers assume a little-endian machine");

// Little-endian binary output (PLY, STL, glTF buffers).
struct Bytes {
    std::string data;
    template <typename T>
    void put(T value) {
        char raw[sizeof(T)];
        std::memcpy(raw, &value, sizeof(T));
        data.append(raw, sizeof(T));
    }
    void putVector(const Eigen::Vector3d& v) {
        put(static_cast<float>(v.x()));
        put(static_cast<float>(v.y()));
        put(static_cast<float>(v.z()));
    }
    void pad(std::size_t multiple, char fill) {
        while (data.size() % multiple != 0) {
            data.push_back(fill);
        }
    }
};

// Texture coordinates: the flat sheet in its bounding square, v upwards (OBJ, glTF flips below).
std::vector<Eigen::Vector2d> textureCoordinates(const SheetMesh& mesh) {
    Eigen::AlignedBox2d box;
    for (const Eigen::Vector2d& p : mesh.flat) {
        box.extend(p);
    }
    const double size = std::max(box.sizes().maxCoeff(), std::numeric_limits<double>::min());
    std::vector<Eigen::Vector2d> uv;
    uv.reserve(mesh.flat.size());
    for (const Eigen::Vector2d& p : mesh.flat) {
        uv.emplace_back((p - box.min()) / size);
    }
    return uv;
}

std::string describe(const MeshHeader& header) {
    return "'" + header.title + "', " + header.frameTitle + " (frame " +
           std::to_string(header.frame) + "), units mm";
}

std::string writeObj(const SheetMesh& mesh, const MeshHeader& header) {
    std::ostringstream out;
    out.precision(10);
    out << "# " << header.creator << " OBJ export: " << describe(header) << "\n";
    if (mesh.verticesPerSegment == 0) {
        out << "# one sheet of " << mesh.segmentCount << " segments sharing " << mesh.folded.size()
            << " vertices, " << mesh.faces.size()
            << " triangles; vt maps the flat sheet (its bounding square) to [0, 1]\n";
    } else {
        out << "# " << mesh.segmentCount << " segments, " << mesh.verticesPerSegment
            << " vertices and " << mesh.faces.size() / std::max(1, mesh.segmentCount)
            << " faces each; vt maps the flat sheet (its bounding square) to [0, 1]\n";
    }
    const std::vector<Eigen::Vector2d> uv = textureCoordinates(mesh);
    for (std::size_t v = 0; v < mesh.folded.size(); ++v) {
        const Eigen::Vector3d& p = mesh.folded[v];
        out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    }
    for (const Eigen::Vector2d& t : uv) {
        out << "vt " << t.x() << ' ' << t.y() << '\n';
    }
    for (const Eigen::Vector3d& n : mesh.faceNormals) {
        out << "vn " << n.x() << ' ' << n.y() << ' ' << n.z() << '\n';
    }
    int segment = -1;
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
        if (mesh.faceSegment[f] != segment) {
            segment = mesh.faceSegment[f];
            out << "g segment_" << segment << '\n';
        }
        out << 'f';
        for (int v : mesh.faces[f]) {
            out << ' ' << v + 1 << '/' << v + 1 << '/' << f + 1;
        }
        out << '\n';
    }
    return out.str();
}

std::string writePly(const SheetMesh& mesh, const MeshHeader& header) {
    std::ostringstream text;
    text << "ply\nformat binary_little_endian 1.0\n";
    text << "comment " << header.creator << " PLY export: " << describe(header) << '\n';
    text << "element vertex " << mesh.folded.size() << '\n'
         << "property float x\nproperty float y\nproperty float z\n"
         << "property float texture_u\nproperty float texture_v\nproperty int segment\n";
    text << "element face " << mesh.faces.size() << '\n'
         << "property list uchar int vertex_indices\nproperty int segment\nend_header\n";
    Bytes bytes;
    bytes.data = text.str();
    const std::vector<Eigen::Vector2d> uv = textureCoordinates(mesh);
    for (std::size_t v = 0; v < mesh.folded.size(); ++v) {
        bytes.putVector(mesh.folded[v]);
        bytes.put(static_cast<float>(uv[v].x()));
        bytes.put(static_cast<float>(uv[v].y()));
        bytes.put(static_cast<std::int32_t>(mesh.vertexSegment[v]));
    }
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
        ROTAFOLD_ASSERT(mesh.faces[f].size() <= 255, "a PLY face lists at most 255 vertices");
        bytes.put(static_cast<std::uint8_t>(mesh.faces[f].size()));
        for (int v : mesh.faces[f]) {
            bytes.put(static_cast<std::int32_t>(v));
        }
        bytes.put(static_cast<std::int32_t>(mesh.faceSegment[f]));
    }
    return bytes.data;
}

std::string writeStl(const SheetMesh& mesh, const MeshHeader& header) {
    Bytes bytes;
    std::string title = header.creator + " STL export: " + describe(header);
    title.resize(80, ' ');
    if (title.rfind("solid", 0) == 0) {
        title[0] = 'S';  // a binary STL must not start with "solid" (readers take it for ASCII)
    }
    bytes.data = title;
    bytes.put(static_cast<std::uint32_t>(mesh.triangles.size()));
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const Eigen::Vector3i& tri = mesh.triangles[t];
        const Eigen::Vector3d& a = mesh.folded[tri[0]];
        const Eigen::Vector3d& b = mesh.folded[tri[1]];
        const Eigen::Vector3d& c = mesh.folded[tri[2]];
        const Eigen::Vector3d cross = (b - a).cross(c - a);
        // The facet's own normal; a degenerate sliver takes its face's.
        bytes.putVector(cross.norm() > 0.0 ? cross.normalized().eval()
                                           : mesh.faceNormals[mesh.triangleFace[t]]);
        bytes.putVector(a);
        bytes.putVector(b);
        bytes.putVector(c);
        bytes.put(static_cast<std::uint16_t>(0));
    }
    return bytes.data;
}

std::string base64(const std::string& data) {
    static const char* const kAlphabet =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((data.size() + 2) / 3 * 4);
    for (std::size_t i = 0; i < data.size(); i += 3) {
        const auto byte = [&](std::size_t k) {
            return k < data.size() ? static_cast<unsigned char>(data[k]) : 0u;
        };
        const unsigned value = (byte(i) << 16) | (byte(i + 1) << 8) | byte(i + 2);
        out.push_back(kAlphabet[(value >> 18) & 63]);
        out.push_back(kAlphabet[(value >> 12) & 63]);
        out.push_back(i + 1 < data.size() ? kAlphabet[(value >> 6) & 63] : '=');
        out.push_back(i + 2 < data.size() ? kAlphabet[value & 63] : '=');
    }
    return out;
}

std::string glbFile(std::string jsonText, Bytes buffer);

std::string writeGltf(const SheetMesh& mesh, const MeshHeader& header, bool binary) {
    using json = nlohmann::ordered_json;
    constexpr int kFloat = 5126, kUnsignedInt = 5125;
    constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
    const std::vector<Eigen::Vector2d> uv = textureCoordinates(mesh);
    Bytes buffer;
    json bufferViews = json::array(), accessors = json::array(), meshes = json::array(),
         nodes = json::array();
    auto view = [&](std::size_t offset, int target) {
        bufferViews.push_back({{"buffer", 0},
                               {"byteOffset", offset},
                               {"byteLength", buffer.data.size() - offset},
                               {"target", target}});
        return static_cast<int>(bufferViews.size()) - 1;
    };
    json children = json::array();
    // The pieces layout: a mesh per segment; the sheet layout: one mesh the segments share.
    const bool shared = mesh.verticesPerSegment == 0;
    const int perSegment = shared ? static_cast<int>(mesh.folded.size()) : mesh.verticesPerSegment;
    const int parts = shared ? 1 : mesh.segmentCount;
    for (int k = 0; k < parts; ++k) {
        const int first = k * perSegment;
        Eigen::AlignedBox3d box;
        std::size_t offset = buffer.data.size();
        for (int v = first; v < first + perSegment; ++v) {
            buffer.putVector(mesh.folded[v]);
            box.extend(mesh.folded[v].cast<float>().cast<double>());
        }
        const int positionView = view(offset, kArrayBuffer);
        offset = buffer.data.size();
        for (int v = first; v < first + perSegment; ++v) {
            buffer.put(static_cast<float>(uv[v].x()));
            buffer.put(static_cast<float>(1.0 - uv[v].y()));  // glTF's v runs downwards
        }
        const int uvView = view(offset, kArrayBuffer);
        offset = buffer.data.size();
        std::size_t indexCount = 0;
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            if (!shared && mesh.faceSegment[mesh.triangleFace[t]] != k) {
                continue;
            }
            for (int c = 0; c < 3; ++c) {
                buffer.put(static_cast<std::uint32_t>(mesh.triangles[t][c] - first));
            }
            indexCount += 3;
        }
        const int indexView = view(offset, kElementArrayBuffer);
        const auto base = static_cast<int>(accessors.size());
        accessors.push_back({{"bufferView", positionView},
                             {"componentType", kFloat},
                             {"count", perSegment},
                             {"type", "VEC3"},
                             {"min", {box.min().x(), box.min().y(), box.min().z()}},
                             {"max", {box.max().x(), box.max().y(), box.max().z()}}});
        accessors.push_back({{"bufferView", uvView},
                             {"componentType", kFloat},
                             {"count", perSegment},
                             {"type", "VEC2"}});
        accessors.push_back({{"bufferView", indexView},
                             {"componentType", kUnsignedInt},
                             {"count", indexCount},
                             {"type", "SCALAR"}});
        const std::string name = shared ? "sheet" : "segment_" + std::to_string(k);
        meshes.push_back({{"name", name},
                          {"primitives",
                           {{{"attributes", {{"POSITION", base}, {"TEXCOORD_0", base + 1}}},
                             {"indices", base + 2},
                             {"material", 0},
                             {"mode", 4}}}}});
        nodes.push_back({{"name", name}, {"mesh", k}});
        children.push_back(k);
    }
    // Millimetres to metres, and the model's z axis (the symmetry axis) up as glTF's y.
    const double halfSqrt2 = std::sqrt(0.5);
    nodes.push_back({{"name", header.title.empty() ? "Rotafold" : header.title},
                     {"children", children},
                     {"rotation", {-halfSqrt2, 0.0, 0.0, halfSqrt2}},
                     {"scale", {0.001, 0.001, 0.001}}});
    json root;
    root["asset"] = {{"version", "2.0"},
                     {"generator", header.creator},
                     {"extras",
                      {{"title", header.title},
                       {"frame_title", header.frameTitle},
                       {"frame", header.frame},
                       {"units", "mm (scene scaled to m)"}}}};
    root["scene"] = 0;
    root["scenes"] = json::array({{{"nodes", {parts}}}});
    root["nodes"] = nodes;
    root["meshes"] = meshes;
    root["materials"] = json::array({{{"name", "paper"},
                                      {"doubleSided", true},
                                      {"pbrMetallicRoughness",
                                       {{"baseColorFactor", {0.93, 0.90, 0.82, 1.0}},
                                        {"metallicFactor", 0.0},
                                        {"roughnessFactor", 0.9}}}}});
    root["accessors"] = accessors;
    root["bufferViews"] = bufferViews;
    json bufferEntry = {{"byteLength", buffer.data.size()}};
    if (!binary) {
        bufferEntry["uri"] = "data:application/octet-stream;base64," + base64(buffer.data);
        root["buffers"] = json::array({bufferEntry});
        return root.dump(1) + "\n";
    }
    root["buffers"] = json::array({bufferEntry});
    return glbFile(root.dump(), std::move(buffer));
}

// GLB: header, a JSON chunk padded with spaces, a BIN chunk padded with zeros.
std::string glbFile(std::string jsonText, Bytes buffer) {
    Bytes jsonChunk;
    jsonChunk.data = std::move(jsonText);
    jsonChunk.pad(4, ' ');
    buffer.pad(4, '\0');
    Bytes glb;
    glb.put(static_cast<std::uint32_t>(0x46546C67));  // "glTF"
    glb.put(static_cast<std::uint32_t>(2));
    glb.put(static_cast<std::uint32_t>(12 + 8 + jsonChunk.data.size() + 8 + buffer.data.size()));
    glb.put(static_cast<std::uint32_t>(jsonChunk.data.size()));
    glb.put(static_cast<std::uint32_t>(0x4E4F534A));  // "JSON"
    glb.data += jsonChunk.data;
    glb.put(static_cast<std::uint32_t>(buffer.data.size()));
    glb.put(static_cast<std::uint32_t>(0x004E4942));  // "BIN\0"
    glb.data += buffer.data;
    return glb.data;
}

// Accessors over one buffer, each with a buffer view of its own, 4-byte aligned.
struct GltfBuilder {
    Bytes buffer;
    nlohmann::ordered_json bufferViews = nlohmann::ordered_json::array();
    nlohmann::ordered_json accessors = nlohmann::ordered_json::array();

    int view(std::size_t offset, int target) {
        nlohmann::ordered_json entry = {
            {"buffer", 0}, {"byteOffset", offset}, {"byteLength", buffer.data.size() - offset}};
        if (target != 0) {
            entry["target"] = target;
        }
        bufferViews.push_back(entry);
        return static_cast<int>(bufferViews.size()) - 1;
    }
    // float VEC3 with its bounds (which the spec requires of POSITION and its targets).
    int vectors(const std::vector<Eigen::Vector3f>& values) {
        const std::size_t offset = buffer.data.size();
        Eigen::AlignedBox3f box;
        for (const Eigen::Vector3f& v : values) {
            buffer.put(v.x());
            buffer.put(v.y());
            buffer.put(v.z());
            box.extend(v);
        }
        accessors.push_back({{"bufferView", view(offset, 34962)},
                             {"componentType", 5126},
                             {"count", values.size()},
                             {"type", "VEC3"},
                             {"min", {box.min().x(), box.min().y(), box.min().z()}},
                             {"max", {box.max().x(), box.max().y(), box.max().z()}}});
        return static_cast<int>(accessors.size()) - 1;
    }
    int textureCoordinates(const std::vector<Eigen::Vector2d>& uv) {
        const std::size_t offset = buffer.data.size();
        for (const Eigen::Vector2d& t : uv) {
            buffer.put(static_cast<float>(t.x()));
            buffer.put(static_cast<float>(1.0 - t.y()));  // glTF's v runs downwards
        }
        accessors.push_back({{"bufferView", view(offset, 34962)},
                             {"componentType", 5126},
                             {"count", uv.size()},
                             {"type", "VEC2"}});
        return static_cast<int>(accessors.size()) - 1;
    }
    int indices(const std::vector<std::uint32_t>& values) {
        const std::size_t offset = buffer.data.size();
        for (std::uint32_t v : values) {
            buffer.put(v);
        }
        accessors.push_back({{"bufferView", view(offset, 34963)},
                             {"componentType", 5125},
                             {"count", values.size()},
                             {"type", "SCALAR"}});
        return static_cast<int>(accessors.size()) - 1;
    }
    // Animation data (no buffer view target); `bounds` for a sampler's input.
    int scalars(const std::vector<float>& values, bool bounds) {
        const std::size_t offset = buffer.data.size();
        for (float v : values) {
            buffer.put(v);
        }
        nlohmann::ordered_json accessor = {{"bufferView", view(offset, 0)},
                                           {"componentType", 5126},
                                           {"count", values.size()},
                                           {"type", "SCALAR"}};
        if (bounds) {
            accessor["min"] = {*std::min_element(values.begin(), values.end())};
            accessor["max"] = {*std::max_element(values.begin(), values.end())};
        }
        accessors.push_back(accessor);
        return static_cast<int>(accessors.size()) - 1;
    }
};

std::vector<Eigen::Vector2d> sheetTextureCoordinates(const std::vector<Eigen::Vector2d>& flat) {
    SheetMesh mesh;
    mesh.flat = flat;
    return textureCoordinates(mesh);
}

}  // namespace

MeshFormat meshFormatFromName(std::string name) {
    if (!name.empty() && name.front() == '.') {
        name.erase(0, 1);
    }
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (name == "obj")
        return MeshFormat::Obj;
    if (name == "ply")
        return MeshFormat::Ply;
    if (name == "stl")
        return MeshFormat::Stl;
    if (name == "gltf")
        return MeshFormat::Gltf;
    if (name == "glb")
        return MeshFormat::Glb;
    throw InvalidInputError("unknown mesh format '" + name + "' (use obj, ply, stl, gltf or glb)");
}

const char* meshFormatExtension(MeshFormat format) {
    switch (format) {
        case MeshFormat::Obj:
            return ".obj";
        case MeshFormat::Ply:
            return ".ply";
        case MeshFormat::Stl:
            return ".stl";
        case MeshFormat::Gltf:
            return ".gltf";
        case MeshFormat::Glb:
            return ".glb";
    }
    return ".obj";
}

std::string writeMesh(const SheetMesh& mesh, MeshFormat format, const MeshHeader& header) {
    switch (format) {
        case MeshFormat::Obj:
            return writeObj(mesh, header);
        case MeshFormat::Ply:
            return writePly(mesh, header);
        case MeshFormat::Stl:
            return writeStl(mesh, header);
        case MeshFormat::Gltf:
            return writeGltf(mesh, header, false);
        case MeshFormat::Glb:
            return writeGltf(mesh, header, true);
    }
    return {};
}

std::string writeSheetAnimation(const SheetTriangulation& sheet,
                                const std::vector<SheetPlacement>& frames,
                                const std::vector<double>& times,
                                const std::vector<std::string>& frameTitles,
                                const MeshHeader& header, bool binary, bool creaseLines) {
    using json = nlohmann::ordered_json;
    ROTAFOLD_ASSERT(
        !frames.empty() && frames.size() == times.size() && frames.size() == frameTitles.size(),
        "an animation needs a time and a title per frame");
    for (std::size_t f = 1; f < times.size(); ++f) {
        if (!(times[f] > times[f - 1])) {
            throw InvalidInputError(
                "an animated glTF needs its frames in increasing order of time (frame " +
                std::to_string(f) + " is not after frame " + std::to_string(f - 1) + ")");
        }
    }
    GltfBuilder gltf;
    // The flat sheet is the base; a frame's target is its displacement from it (in float, so
    // base + target is the frame to float precision).
    std::vector<Eigen::Vector3f> base;
    for (const Eigen::Vector2d& p : sheet.flat) {
        base.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f);
    }
    const int position = gltf.vectors(base);
    const int uv = gltf.textureCoordinates(sheetTextureCoordinates(sheet.flat));
    std::vector<std::uint32_t> front, back, lines;
    for (const Eigen::Vector3i& t : sheet.triangles) {
        front.insert(front.end(),
                     {static_cast<std::uint32_t>(t[0]), static_cast<std::uint32_t>(t[1]),
                      static_cast<std::uint32_t>(t[2])});
        back.insert(back.end(), {static_cast<std::uint32_t>(t[0]), static_cast<std::uint32_t>(t[2]),
                                 static_cast<std::uint32_t>(t[1])});
    }
    for (std::size_t e = 0; e < sheet.edges.size(); ++e) {
        if (sheet.edgeKinds[e] == EdgeKind::CentralCrease ||
            sheet.edgeKinds[e] == EdgeKind::BoundaryCrease) {
            lines.push_back(static_cast<std::uint32_t>(sheet.edges[e][0]));
            lines.push_back(static_cast<std::uint32_t>(sheet.edges[e][1]));
        }
    }
    const int frontIndices = gltf.indices(front);
    const int backIndices = gltf.indices(back);
    const int lineIndices = creaseLines && !lines.empty() ? gltf.indices(lines) : -1;
    json targets = json::array(), lineTargets = json::array();
    for (const SheetPlacement& frame : frames) {
        std::vector<Eigen::Vector3f> displacement;
        displacement.reserve(base.size());
        for (std::size_t v = 0; v < base.size(); ++v) {
            displacement.push_back(frame.vertices[v].cast<float>() - base[v]);
        }
        const int target = gltf.vectors(displacement);
        targets.push_back({{"POSITION", target}});
        lineTargets.push_back({{"POSITION", target}});
    }
    // Frame k: weight 1 on target k, 0 on the others; LINEAR blends neighbouring frames.
    const std::size_t count = frames.size();
    std::vector<float> keyTimes, weights(count * count, 0.0f);
    for (std::size_t k = 0; k < count; ++k) {
        keyTimes.push_back(static_cast<float>(times[k]));
        weights[k * count + k] = 1.0f;
    }
    const int input = gltf.scalars(keyTimes, true);
    const int output = gltf.scalars(weights, false);

    json primitives = json::array();
    primitives.push_back({{"attributes", {{"POSITION", position}, {"TEXCOORD_0", uv}}},
                          {"indices", frontIndices},
                          {"material", 0},
                          {"mode", 4},
                          {"targets", targets}});
    primitives.push_back({{"attributes", {{"POSITION", position}, {"TEXCOORD_0", uv}}},
                          {"indices", backIndices},
                          {"material", 1},
                          {"mode", 4},
                          {"targets", targets}});
    if (lineIndices >= 0) {
        primitives.push_back({{"attributes", {{"POSITION", position}}},
                              {"indices", lineIndices},
                              {"material", 2},
                              {"mode", 1},
                              {"targets", lineTargets}});
    }
    json initialWeights = json::array();
    for (std::size_t k = 0; k < count; ++k) {
        initialWeights.push_back(k == 0 ? 1.0 : 0.0);
    }
    json root;
    root["asset"] = {
        {"version", "2.0"},
        {"generator", header.creator},
        {"extras",
         {{"title", header.title}, {"frames", count}, {"units", "mm (scene scaled to m)"}}}};
    root["scene"] = 0;
    root["scenes"] = json::array({{{"nodes", {1}}}});
    const double halfSqrt2 = std::sqrt(0.5);
    root["nodes"] = json::array({{{"name", "sheet"}, {"mesh", 0}},
                                 {{"name", header.title.empty() ? "Rotafold" : header.title},
                                  {"children", {0}},
                                  {"rotation", {-halfSqrt2, 0.0, 0.0, halfSqrt2}},
                                  {"scale", {0.001, 0.001, 0.001}}}});
    root["meshes"] = json::array({{{"name", "sheet"},
                                   {"primitives", primitives},
                                   {"weights", initialWeights},
                                   {"extras", {{"targetNames", frameTitles}}}}});
    const auto paper = [](const char* name, std::array<double, 4> colour) {
        return json{
            {"name", name},
            {"doubleSided", false},
            {"pbrMetallicRoughness",
             {{"baseColorFactor", colour}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.9}}}};
    };
    root["materials"] = json::array({paper("paper front", {0.93, 0.90, 0.82, 1.0}),
                                     paper("paper back", {0.55, 0.68, 0.82, 1.0}),
                                     paper("crease", {0.35, 0.18, 0.12, 1.0})});
    root["animations"] = json::array(
        {{{"name", "folding"},
          {"samplers", {{{"input", input}, {"output", output}, {"interpolation", "LINEAR"}}}},
          {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}}}}});
    root["accessors"] = gltf.accessors;
    root["bufferViews"] = gltf.bufferViews;
    json bufferEntry = {{"byteLength", gltf.buffer.data.size()}};
    if (!binary) {
        bufferEntry["uri"] = "data:application/octet-stream;base64," + base64(gltf.buffer.data);
        root["buffers"] = json::array({bufferEntry});
        return root.dump(1) + "\n";
    }
    root["buffers"] = json::array({bufferEntry});
    return glbFile(root.dump(), std::move(gltf.buffer));
}

std::vector<std::filesystem::path> seriesPaths(const std::filesystem::path& path,
                                               const std::vector<int>& frames, int frameCount) {
    if (frames.size() <= 1) {
        return {path};
    }
    const int width = static_cast<int>(std::to_string(std::max(1, frameCount - 1)).size());
    std::vector<std::filesystem::path> paths;
    for (int frame : frames) {
        std::ostringstream name;
        name << path.stem().string() << '-' << std::setw(std::max(4, width)) << std::setfill('0')
             << frame << path.extension().string();
        paths.push_back(path.parent_path() / name.str());
    }
    return paths;
}

namespace {

std::vector<std::filesystem::path> exportSheetMeshFiles(const Project& project,
                                                        const ExportOptions& options,
                                                        MeshFormat format,
                                                        const std::filesystem::path& path,
                                                        const MeshExportSettings& settings) {
    if (!(settings.thickness >= 0.0) || !std::isfinite(settings.thickness)) {
        throw InvalidInputError("the paper thickness must be 0 (none) or a positive number of mm");
    }
    if (!(settings.framesPerSecond >= 1.0 && settings.framesPerSecond <= 120.0)) {
        throw InvalidInputError("the frame rate must be from 1 to 120 frames per second");
    }
    const std::vector<ExportedFrame> frames = collectExportFrames(project, options);
    const SegmentBuilder builder = makeBuilder(project, options.sampling);
    const SheetExport exported =
        sheetExport(builder, frames, options.sheet, options.sheetReport, options.cancel);
    std::vector<std::filesystem::path> paths;
    std::vector<std::string> files;
    if (format == MeshFormat::Gltf || format == MeshFormat::Glb) {
        if (settings.thickness > 0.0) {
            throw InvalidInputError(
                "the glTF animation holds the sheet itself; export a "
                "thickened solid as OBJ, PLY or STL");
        }
        std::vector<double> times;
        std::vector<std::string> titles;
        for (const ExportedFrame& frame : frames) {
            times.push_back(frame.frame / settings.framesPerSecond);
            titles.push_back(frame.title);
        }
        const MeshHeader header{options.creator, project.title, "", frames.front().frame};
        files.push_back(writeSheetAnimation(exported.sheet, exported.placements, times, titles,
                                            header, format == MeshFormat::Glb,
                                            settings.creaseLines));
        paths.push_back(path);
    } else {
        std::vector<int> numbers;
        for (const ExportedFrame& frame : frames) {
            numbers.push_back(frame.frame);
        }
        paths = seriesPaths(path, numbers, project.motion.frameCount);
        for (std::size_t f = 0; f < frames.size(); ++f) {
            const MeshHeader header{options.creator, project.title, frames[f].title,
                                    frames[f].frame};
            const SheetPlacement& placement = exported.placements[f];
            const SheetMesh mesh =
                settings.thickness > 0.0
                    ? solidMeshOf(exported.sheet,
                                  thickenSheet(exported.sheet, placement, settings.thickness))
                    : sheetMeshOf(exported.sheet, placement);
            files.push_back(writeMesh(mesh, format, header));
        }
    }
    // A cancel while the files were built writes none of them.
    if (options.cancel && options.cancel->load()) {
        throw CancelledError();
    }
    for (std::size_t k = 0; k < files.size(); ++k) {
        writeFileAtomically(paths[k], files[k]);
    }
    return paths;
}

}  // namespace

std::vector<std::filesystem::path> exportMeshFiles(const Project& project,
                                                   const ExportOptions& options, MeshFormat format,
                                                   const std::filesystem::path& path,
                                                   const MeshExportSettings& settings) {
    if (options.mesh == MeshLayout::Sheet) {
        return exportSheetMeshFiles(project, options, format, path, settings);
    }
    if (settings.thickness > 0.0) {
        throw InvalidInputError(
            "a thickened mesh needs the sheet layout (the pieces do not join into one solid)");
    }
    const std::vector<ExportedFrame> frames = collectExportFrames(project, options);
    const CreasePattern pattern(project.pattern, options.sampling.curveSegments);
    std::vector<int> numbers;
    for (const ExportedFrame& frame : frames) {
        numbers.push_back(frame.frame);
    }
    const std::vector<std::filesystem::path> paths =
        seriesPaths(path, numbers, project.motion.frameCount);
    // Everything is built before the first file is written: a failure leaves no partial series.
    std::vector<std::string> files;
    for (const ExportedFrame& frame : frames) {
        const MeshHeader header{options.creator, project.title, frame.title, frame.frame};
        files.push_back(writeMesh(sheetMesh(frame.shape, pattern, frame.pose), format, header));
    }
    // A cancel while the files were built writes none of them.
    if (options.cancel && options.cancel->load()) {
        throw CancelledError();
    }
    for (std::size_t k = 0; k < files.size(); ++k) {
        writeFileAtomically(paths[k], files[k]);
    }
    return paths;
}

}  // namespace rotafold
