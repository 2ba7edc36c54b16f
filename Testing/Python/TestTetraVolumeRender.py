#!/usr/bin/env python3
"""One mapper (--mapper NAME) on the small wavelet scene (24,576 tets, 200x200):

1. an existing pipeline renders with VTK's vtkProjectedTetrahedraMapper;
2. the mapper under test is swapped in (same input connection, same vtkVolumeProperty) and
   the image is compared with Baseline/TestTetraVolumeRender_<NAME>.png;
3. the transfer function is edited in place (spike moved, recoloured), the scene re-rendered
   and compared with Baseline/TestTetraVolumeRender_<NAME>_edit.png; the edit must change
   the image (a mapper that keeps a stale TF table fails here).

A mapper that is not built exits with 125 (ctest: Not Run). Usage outside ctest:
  python3 TestTetraVolumeRender.py --mapper vtkTetraVolumeMapper -B Testing/Baseline -T /tmp
"""

import numpy

import tvtesting
from vtkmodules.test import Testing
from vtkmodules.vtkRenderingVolume import vtkProjectedTetrahedraMapper

MAPPER_NAME, MAPPER_CLASS = tvtesting.take_mapper_argument()
THRESHOLD = 0.05  # vtkImageDifference thresholded error (reruns: 0.0; VTK PT vs Bunyk: 0.24)


class TestTetraVolumeRender(Testing.vtkTest):
    def testSwapInAndEditTF(self):
        source = tvtesting.wavelet_source(8)
        split = tvtesting.tetrahedralize(source)
        prop = tvtesting.make_property()
        existing = vtkProjectedTetrahedraMapper()
        existing.SetInputConnection(split.GetOutputPort())
        volume = tvtesting.make_volume(existing, prop)
        ren, win = tvtesting.make_view(volume)
        win.Render()
        before = tvtesting.window_rgb(win)
        self.assertGreater(before.max(), 0.2, "vtkProjectedTetrahedraMapper drew nothing")

        mapper = MAPPER_CLASS()
        mapper.SetInputConnection(existing.GetInputConnection(0, 0))
        volume.SetMapper(mapper)
        win.Render()
        first = tvtesting.window_rgb(win)
        covered = (first.max(axis=2) > 4.0 / 255.0).mean()
        self.assertGreater(covered, 0.2, "%s covers %.3f of the image" % (MAPPER_NAME, covered))
        if MAPPER_NAME == "vtkTetraVolumeMapper":
            self.checkAutoMethod(mapper, win)
        Testing.compareImage(win, tvtesting.baseline("TestTetraVolumeRender_%s.png"
                                                     % MAPPER_NAME), threshold=THRESHOLD)

        tvtesting.edit_property(prop)
        win.Render()
        edited = tvtesting.window_rgb(win)
        change = numpy.abs(edited - first).mean()
        self.assertGreater(change, 2.0 / 255.0,
                           "the TF edit did not change %s's image (mean |diff| %.5f)"
                           % (MAPPER_NAME, change))
        Testing.compareImage(win, tvtesting.baseline("TestTetraVolumeRender_%s_edit.png"
                                                     % MAPPER_NAME), threshold=THRESHOLD)

    def checkAutoMethod(self, mapper, win):
        """Auto on a software GL (GL_RENDERER llvmpipe, softpipe, SWR, OSMesa): the CPU ray
        caster, with the reason; on another GL, a GPU method."""
        renderer = mapper.GetLastGLRenderer()
        caps = win.ReportCapabilities() or ""
        self.assertIn(renderer, caps, "the mapper read the window's GL_RENDERER")
        print("GL_RENDERER %s: method %d (%s)" % (renderer, mapper.GetLastMethod(),
                                                  mapper.GetLastFallbackReason()))
        if any(n in renderer.lower() for n in ("llvmpipe", "softpipe", "swr", "osmesa")):
            self.assertTrue(mapper.IsSoftwareGLRenderer(renderer))
            self.assertEqual(mapper.GetLastMethod(), mapper.CPURayCast)
            self.assertEqual(mapper.GetLastFallbackReasonCode(), mapper.SoftwareGL)
            self.assertIn("software rasterizer", mapper.GetLastFallbackReason())
        else:
            self.assertNotEqual(mapper.GetLastMethod(), mapper.CPURayCast)


if __name__ == "__main__":
    Testing.main([(TestTetraVolumeRender, "test")])
