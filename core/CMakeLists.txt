# rotafold::core — Qt-free geometry, motion and file formats (Eigen, nlopt, nlohmann-json).
add_library(rotafold_core STATIC
    src/atomic_file.cpp
    src/thread_priority.cpp
    src/collision.cpp
    src/constrained_delaunay.cpp
    src/crease_pattern.cpp
    src/design_corpus.cpp
    src/error.cpp
    src/fold_parameters.cpp
    src/frenet.cpp
    src/boundary_fold.cpp
    src/evaluation.cpp
    src/gap.cpp
    src/export_frames.cpp
    src/export_job.cpp
    src/bounded_file.cpp
    src/file_extension.cpp
    src/fold_format.cpp
    src/fold_json.h
    src/fold_sheet_export.cpp
    src/mesh_export.cpp
    src/crease_pattern_print.cpp
    src/data_export.cpp
    src/vector_page.cpp
    src/metrics_chart_page.cpp
    src/project.cpp
    src/project_file.cpp
    src/prototype_files.cpp
    src/ruling_design.cpp
    src/ruling_edit.cpp
    src/metrics.cpp
    src/motion.cpp
    src/motion_generator.cpp
    src/motion_generator_final.cpp
    src/parallel.cpp
    src/pchip.cpp
    src/plane_geometry.h
    src/pose_optimizer.cpp
    src/sampling.cpp
    src/segment_builder.cpp
    src/segment_shape.cpp
    src/segment_edges.cpp
    src/segment_pose.cpp
    src/seam_closure.cpp
    src/final_state_search.cpp
    src/band_problem.h
    src/repair.cpp
    src/sheet_mesh.cpp
    src/shape_optimizer.cpp
    src/shape_search_problem.h
)
add_library(rotafold::core ALIAS rotafold_core)
set_target_properties(rotafold_core PROPERTIES AUTOMOC OFF AUTORCC OFF)
target_include_directories(rotafold_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rotafold_core
    PUBLIC Eigen3::Eigen
    PRIVATE nlohmann_json::nlohmann_json NLopt::nlopt_cxx Threads::Threads rotafold_warnings)
rotafold_precompile_headers(rotafold_core <algorithm> <cmath> <functional> <optional> <sstream>
                            <string> <vector> <Eigen/Core> <Eigen/Geometry>)
