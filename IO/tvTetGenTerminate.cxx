// SPDX-License-Identifier: BSD-3-Clause
// TetGen 1.5.0's terminatetetgen(m, code) (tetgen.h, built with TETLIBRARY) frees the mesh and
// then throws the code. The tetgenmesh on tetrahedralize()'s stack frees it again while the
// exception unwinds: a double free that crashes the process on every TetGen failure (a
// self-intersecting surface, for one), so the throw cannot be caught. libtet calls
// terminatetetgen through its PLT (a weak, exported symbol), and this library comes before
// libtet in the lookup order, so this definition is the one libtet uses: it only throws, and
// the mesh is freed once, by its destructor. vtkTetGenTetrahedralize catches the code.
//
// This file must not include tetgen.h (which defines the inline original).
class tetgenmesh;

__attribute__((visibility("default"))) void terminatetetgen(tetgenmesh*, int code)
{
  throw code;
}
