"""TetraVolume: direct volume rendering of tetrahedral meshes, for VTK and ParaView.

    import tetravolume
    mesh = tetravolume.vtkTetraMesh()
    mesh.Build(grid)

Every public class of the three C++ modules is here: TetraVolume::Core (vtkTetraMesh,
vtkTetraTransferFunction, vtkTetraReferenceRenderer, ...), TetraVolume::IO
(vtkStructuredToTetrahedra, vtkTetGenReader, ...) and TetraVolume::OpenGL (the mappers); each
class also stays in the extension module of its own C++ module (tetravolume.vtkTetraVolumeCore,
tetravolume.vtkTetraVolumeIO, tetravolume.vtkTetraVolumeOpenGL). The VTK rendering modules
whose object factories the mappers and render windows need are imported too, so a script
needs nothing else from vtkmodules to render.
"""

import sys as _sys

try:
    import vtkmodules as _vtkmodules  # noqa: F401
except ModuleNotFoundError as _e:  # another interpreter than the one VTK's Python modules are for
    raise ImportError(
        "tetravolume needs VTK's Python modules (vtkmodules), which this interpreter (%s, Python "
        "%d.%d) does not have. On Debian they come with python3-paraview and are installed for "
        "/usr/bin/python3 only: run the script with /usr/bin/python3 after "
        "'eval \"$(./run env)\"', or with './run python SCRIPT' from the TetraVolume checkout. "
        "A virtual environment sees them only if it was made with --system-site-packages."
        % (_sys.executable, _sys.version_info[0], _sys.version_info[1])) from _e

# Object-factory overrides: vtkRenderWindow -> vtkXOpenGLRenderWindow, the OpenGL volume
# mappers, text and interaction. Imported before the wrapped modules so that the classes
# created from those find them.
from vtkmodules import vtkRenderingOpenGL2 as _vtkRenderingOpenGL2  # noqa: F401
from vtkmodules import vtkRenderingVolumeOpenGL2 as _vtkRenderingVolumeOpenGL2  # noqa: F401
from vtkmodules import vtkRenderingFreeType as _vtkRenderingFreeType  # noqa: F401
from vtkmodules import vtkInteractionStyle as _vtkInteractionStyle  # noqa: F401

from .vtkTetraVolumeCore import *  # noqa: F401,F403
from .vtkTetraVolumeIO import *  # noqa: F401,F403
from .vtkTetraVolumeOpenGL import *  # noqa: F401,F403

# The mapper classes of TetraVolume::OpenGL, as far as this build has them.
MAPPER_CLASS_NAMES = ("vtkTetraVolumeMapper", "vtkOpenGLTetraRayCastMapper",
                      "vtkOpenGLCellProjectionMapper")


def available_mappers():
    """Names of the TetraVolume mapper classes present in this build."""
    return [n for n in MAPPER_CLASS_NAMES if n in globals()]
