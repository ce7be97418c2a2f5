#pragma once
// VTK's vtkSMPTools.h does not compile as C++20 (a constructor named by its template-id), so the
// one call the scene needs from it is made from a C++17 file (render/CMakeLists.txt).

namespace rotafold::render {

// Makes VTK's threaded loops (vtkSMPTools) run sequentially in this process; false when VTK
// refused the backend.
bool useSequentialVtkLoops();

}  // namespace rotafold::render
