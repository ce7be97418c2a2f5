// The mesh exports read back by VTK's own readers (the library Rotafold's users' tools share
// code with): vertex and face counts and the bounds match the model. Only built with VTK.

#include <gtest/gtest.h>
#include <vtkCompositeDataIterator.h>
#include <vtkGLTFReader.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkNew.h>
#include <vtkOBJReader.h>
#include <vtkPLYReader.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSTLReader.h>
#include <vtkSmartPointer.h>

#include <unistd.h>
#include <filesystem>

#include "core/test_support.h"
#include "rotafold/atomic_file.h"
#include "rotafold/evaluation.h"
#include "rotafold/export_frames.h"
#include "rotafold/mesh_export.h"
#include "rotafold/project_file.h"

namespace rotafold {
namespace {

namespace fs = std::filesystem;

class MeshReadback : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        const Project project = readProjectFile(test::dataPath("export/tiny-sphere.rfold"));
        ExportOptions options;
        options.sampling = project.exportSampling;
        options.keyFrames = {2};
        const ExportedFrame frame = collectExportFrames(project, options).front();
        mesh = new SheetMesh(
            sheetMesh(frame.shape, CreasePattern(project.pattern, options.sampling.curveSegments),
                      frame.pose));
        for (const Eigen::Vector3d& p : mesh->folded) {
            bounds.extend(p);
        }
        folder = fs::temp_directory_path() / ("rotafold-readback-" + std::to_string(::getpid()));
        fs::create_directories(folder);
    }
    static void TearDownTestSuite() {
        fs::remove_all(folder);
        delete mesh;
    }
    static fs::path write(MeshFormat format) {
        const fs::path path = folder / (std::string("mesh") + meshFormatExtension(format));
        writeFileAtomically(path, writeMesh(*mesh, format, {}));
        return path;
    }
    static void expectBounds(const double* vtkBounds, double scale, double tolerance) {
        EXPECT_NEAR(vtkBounds[0], scale * bounds.min().x(), tolerance);
        EXPECT_NEAR(vtkBounds[1], scale * bounds.max().x(), tolerance);
        EXPECT_NEAR(vtkBounds[2], scale * bounds.min().y(), tolerance);
        EXPECT_NEAR(vtkBounds[3], scale * bounds.max().y(), tolerance);
        EXPECT_NEAR(vtkBounds[4], scale * bounds.min().z(), tolerance);
        EXPECT_NEAR(vtkBounds[5], scale * bounds.max().z(), tolerance);
    }
    static inline SheetMesh* mesh = nullptr;
    static inline Eigen::AlignedBox3d bounds;
    static inline fs::path folder;
};

TEST_F(MeshReadback, ObjByVtk) {
    vtkNew<vtkOBJReader> reader;
    reader->SetFileName(write(MeshFormat::Obj).c_str());
    reader->Update();
    vtkPolyData* data = reader->GetOutput();
    // VTK's OBJ reader splits a vertex for each distinct (position, texture, normal) corner.
    EXPECT_GE(data->GetNumberOfPoints(), static_cast<vtkIdType>(mesh->folded.size()));
    EXPECT_EQ(data->GetNumberOfPolys(), static_cast<vtkIdType>(mesh->faces.size()));
    EXPECT_NE(data->GetPointData()->GetTCoords(), nullptr);
    EXPECT_NE(data->GetPointData()->GetNormals(), nullptr);
    expectBounds(data->GetBounds(), 1.0, 1e-4);  // VTK reads OBJ as float32
}

TEST_F(MeshReadback, PlyByVtk) {
    vtkNew<vtkPLYReader> reader;
    reader->SetFileName(write(MeshFormat::Ply).c_str());
    reader->Update();
    vtkPolyData* data = reader->GetOutput();
    EXPECT_EQ(data->GetNumberOfPoints(), static_cast<vtkIdType>(mesh->folded.size()));
    EXPECT_EQ(data->GetNumberOfPolys(), static_cast<vtkIdType>(mesh->faces.size()));
    EXPECT_NE(data->GetPointData()->GetTCoords(), nullptr);
    expectBounds(data->GetBounds(), 1.0, 1e-4);  // float32
}

TEST_F(MeshReadback, StlByVtk) {
    vtkNew<vtkSTLReader> reader;
    reader->SetFileName(write(MeshFormat::Stl).c_str());
    reader->MergingOff();
    reader->Update();
    vtkPolyData* data = reader->GetOutput();
    EXPECT_EQ(data->GetNumberOfPolys(), static_cast<vtkIdType>(mesh->triangles.size()));
    expectBounds(data->GetBounds(), 1.0, 1e-4);
}

// glTF: the scene's root node scales mm to m and turns z up into y up; the reader applies it.
void expectGltf(const fs::path& path, const SheetMesh& mesh, const Eigen::AlignedBox3d& bounds) {
    vtkNew<vtkGLTFReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkMultiBlockDataSet* scene = reader->GetOutput();
    ASSERT_NE(scene, nullptr);
    vtkIdType points = 0, cells = 0;
    Eigen::AlignedBox3d box;
    vtkSmartPointer<vtkCompositeDataIterator> it;
    it.TakeReference(scene->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem()) {
        auto* poly = vtkPolyData::SafeDownCast(it->GetCurrentDataObject());
        if (!poly) {
            continue;
        }
        points += poly->GetNumberOfPoints();
        cells += poly->GetNumberOfCells();
        double b[6];
        poly->GetBounds(b);
        box.extend(Eigen::Vector3d(b[0], b[2], b[4]));
        box.extend(Eigen::Vector3d(b[1], b[3], b[5]));
    }
    EXPECT_EQ(points, static_cast<vtkIdType>(mesh.folded.size()));
    EXPECT_EQ(cells, static_cast<vtkIdType>(mesh.triangles.size()));
    // (x, y, z) mm → (x, z, −y) m.
    EXPECT_NEAR(box.min().x(), 1e-3 * bounds.min().x(), 1e-7);
    EXPECT_NEAR(box.max().x(), 1e-3 * bounds.max().x(), 1e-7);
    EXPECT_NEAR(box.min().y(), 1e-3 * bounds.min().z(), 1e-7);
    EXPECT_NEAR(box.max().y(), 1e-3 * bounds.max().z(), 1e-7);
    EXPECT_NEAR(box.min().z(), -1e-3 * bounds.max().y(), 1e-7);
    EXPECT_NEAR(box.max().z(), -1e-3 * bounds.min().y(), 1e-7);
}

TEST_F(MeshReadback, GltfByVtk) {
    expectGltf(write(MeshFormat::Gltf), *mesh, bounds);
}

TEST_F(MeshReadback, GlbByVtk) {
    expectGltf(write(MeshFormat::Glb), *mesh, bounds);
}

// The sheet layout's glTF animation: VTK reads one animation of the whole motion, and at each
// key frame's time its morphed sheet is that frame's sheet mesh.
TEST(SheetAnimationReadback, VtkPlaysTheMorphTargetsAsTheFrames) {
    const Project project = readProjectFile(test::examplePath("origami-sphere-6.rfold"));
    ExportOptions options;
    options.sampling = test::samplingWith(81);
    for (int k = 0; k < static_cast<int>(project.keyFrames.size()); ++k) {
        options.keyFrames.push_back(k);
    }
    const std::vector<ExportedFrame> frames = collectExportFrames(project, options);
    const SheetExport sheet = sheetExport(makeBuilder(project, options.sampling), frames, {});
    const fs::path path =
        fs::temp_directory_path() / ("rotafold-sheet-" + std::to_string(::getpid()) + ".glb");
    MeshExportSettings settings;
    settings.framesPerSecond = 24.0;
    ASSERT_EQ(exportMeshFiles(project, options, MeshFormat::Glb, path, settings).size(), 1u);

    vtkNew<vtkGLTFReader> reader;
    reader->SetFileName(path.c_str());
    reader->SetFrameRate(24);
    reader->UpdateInformation();
    ASSERT_EQ(reader->GetNumberOfAnimations(), 1);
    EXPECT_NEAR(reader->GetAnimationDuration(0), frames.back().frame / 24.0, 1e-4);
    reader->EnableAnimation(0);
    reader->ApplyDeformationsToGeometryOn();
    for (std::size_t k = 0; k < frames.size(); ++k) {
        SCOPED_TRACE("key frame " + std::to_string(k));
        reader->UpdateTimeStep(frames[k].frame / 24.0);
        vtkSmartPointer<vtkCompositeDataIterator> it;
        it.TakeReference(reader->GetOutput()->NewIterator());
        it->InitTraversal();
        ASSERT_FALSE(it->IsDoneWithTraversal());
        auto* poly = vtkPolyData::SafeDownCast(it->GetCurrentDataObject());
        ASSERT_NE(poly, nullptr);
        ASSERT_EQ(poly->GetNumberOfPoints(), sheet.sheet.vertexCount());
        double worst = 0.0;
        for (vtkIdType v = 0; v < poly->GetNumberOfPoints(); ++v) {
            double p[3];
            poly->GetPoint(v, p);
            const Eigen::Vector3d& q = sheet.placements[k].vertices[v];
            // (x, y, z) mm → (x, z, −y) m.
            worst = std::max(worst, (Eigen::Vector3d(p[0], p[1], p[2]) -
                                     1e-3 * Eigen::Vector3d(q.x(), q.z(), -q.y()))
                                        .norm());
        }
        EXPECT_LT(worst, 1e-7);  // [m]: float precision of 0.2 m coordinates
    }
    fs::remove(path);
}

}  // namespace
}  // namespace rotafold
