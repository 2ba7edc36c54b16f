"""TetraVolume: direct volume rendering of tetrahedral meshes, for VTK and ParaView.

    import tetravolume
    mesh = tetravolume.vtkTetraMesh()
    mesh.Build(grid)

Every public class of the C++ module is here (vtkTetraMesh, vtkTetraTransferFunction,
vtkStructuredToTetrahedra, the mappers when they are built, ...). The VTK rendering modules
whose object factories the mappers and render windows need are imported too, so a script
needs nothing else from vtkmodules to render.
"""

# Object-factory overrides: vtkRenderWindow -> vtkXOpenGLRenderWindow, the OpenGL volume
# mappers, text and interaction. Imported before the wrapped module so that classes created
# from it find them.
from vtkmodules import vtkRenderingOpenGL2 as _vtkRenderingOpenGL2  # noqa: F401
from vtkmodules import vtkRenderingVolumeOpenGL2 as _vtkRenderingVolumeOpenGL2  # noqa: F401
from vtkmodules import vtkRenderingFreeType as _vtkRenderingFreeType  # noqa: F401
from vtkmodules import vtkInteractionStyle as _vtkInteractionStyle  # noqa: F401

from .vtkTetraVolume import *  # noqa: F401,F403

# The mapper classes of the module, as far as this build has them.
MAPPER_CLASS_NAMES = ("vtkTetraVolumeMapper", "vtkOpenGLTetraRayCastMapper",
                      "vtkOpenGLCellProjectionMapper")


def available_mappers():
    """Names of the TetraVolume mapper classes present in this build."""
    return [n for n in MAPPER_CLASS_NAMES if n in globals()]
