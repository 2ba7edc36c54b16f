# The ParaView plugin TetraVolumePlugin (included from the top-level CMakeLists.txt).
# It adds the representation type "Tetra Volume" for unstructured grids. The plugin is built
# into build/lib/paraview-5.11/plugins/TetraVolumePlugin/ (PV_PLUGIN_PATH, see ./run env).
# paraview_plugin_build makes a loadable module only with BUILD_SHARED_LIBS=ON.
# OPTIONAL_COMPONENTS: a required RemotingViews makes ParaView's config require every VTK
# third-party package its VTK modules were built with, headers included (liblz4-dev, ...),
# which a plugin does not need. The imported targets are there either way; check them.
find_package(ParaView QUIET OPTIONAL_COMPONENTS RemotingViews)
if (NOT TARGET ParaView::RemotingViews)
  message(STATUS "TetraVolume: ParaView not found; no plugin")
  return ()
endif ()
if (NOT BUILD_SHARED_LIBS)
  message(WARNING "TetraVolume: the ParaView plugin needs BUILD_SHARED_LIBS=ON; not built")
  return ()
endif ()

set(TETRAVOLUME_PLUGIN_SUBDIRECTORY "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins")
paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_LIST_DIR}/paraview.plugin"
  PROVIDES_PLUGINS _tv_plugins
  ENABLE_BY_DEFAULT ON
  HIDE_PLUGINS_FROM_CACHE ON)
paraview_plugin_build(
  PLUGINS ${_tv_plugins}
  TARGET TetraVolume::paraview_plugins
  LIBRARY_SUBDIRECTORY "${TETRAVOLUME_PLUGIN_SUBDIRECTORY}"
  PLUGINS_FILE_NAME "tetravolume.plugins.xml"
  INSTALL_HEADERS OFF
  DISABLE_XML_DOCUMENTATION ON)
set(TETRAVOLUME_PLUGIN_DIR
  "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${TETRAVOLUME_PLUGIN_SUBDIRECTORY}/TetraVolumePlugin"
  CACHE INTERNAL "where TetraVolumePlugin.so is built")
