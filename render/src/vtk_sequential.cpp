#include "vtk_sequential.h"

#include <vtkSMPTools.h>

namespace rotafold::render {

bool useSequentialVtkLoops() {
    return vtkSMPTools::SetBackend("Sequential");
}

}  // namespace rotafold::render
