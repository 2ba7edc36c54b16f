// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetGenReader.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkTetGenReader);

vtkTetGenReader::vtkTetGenReader()
{
  this->SetNumberOfInputPorts(0);
}

vtkTetGenReader::~vtkTetGenReader()
{
  this->SetFileName(nullptr);
}

int vtkTetGenReader::FillInputPortInformation(int, vtkInformation*)
{
  return 1;
}

namespace
{
bool EndsWith(const std::string& s, const std::string& e)
{
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

struct ParseError
{
  std::string Message;
};

/// One TetGen text file: lines with '#' comments removed, blank lines skipped.
class TetGenFile
{
public:
  bool Open(const std::string& path)
  {
    this->Path = path;
    this->In.open(path);
    return this->In.good();
  }

  /// Next line with at least one value; false at the end of the file.
  bool Next()
  {
    std::string line;
    while (std::getline(this->In, line))
    {
      ++this->Line;
      const size_t hash = line.find('#');
      if (hash != std::string::npos)
      {
        this->Comments.push_back(line.substr(hash + 1));
        line.resize(hash);
      }
      this->Tokens.clear();
      std::istringstream ss(line);
      std::string t;
      while (ss >> t)
      {
        this->Tokens.push_back(t);
      }
      if (!this->Tokens.empty())
      {
        return true;
      }
    }
    return false;
  }

  /// The next value line, or an error saying what was expected there.
  void Require(const std::string& what)
  {
    if (!this->Next())
    {
      this->Fail("unexpected end of file (truncated?) after line " + std::to_string(this->Line) +
        ": expected " + what);
    }
  }

  [[noreturn]] void Fail(const std::string& what) const
  {
    throw ParseError{ this->Path + ": " + what };
  }

  [[noreturn]] void FailHere(const std::string& what) const
  {
    this->Fail("line " + std::to_string(this->Line) + ": " + what);
  }

  void ExpectCount(size_t n, const std::string& what) const
  {
    if (this->Tokens.size() != n)
    {
      this->FailHere("expected " + std::to_string(n) + " values (" + what + "), found " +
        std::to_string(this->Tokens.size()));
    }
  }

  long long Int(size_t k, const char* what) const
  {
    const std::string& t = this->Tokens[k];
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(t.c_str(), &end, 10);
    if (end == t.c_str() || *end != '\0' || errno == ERANGE)
    {
      this->FailHere(std::string("expected an integer ") + what + ", found '" + t + "'");
    }
    return v;
  }

  double Real(size_t k, const char* what, bool finite = true) const
  {
    const std::string& t = this->Tokens[k];
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0')
    {
      this->FailHere(std::string("expected a number ") + what + ", found '" + t + "'");
    }
    if (finite && !std::isfinite(v))
    {
      this->FailHere(std::string("expected a finite number ") + what + ", found '" + t + "'");
    }
    return v;
  }

  /// A header count at token k (or `def` when the header is shorter), within [lo, hi].
  long long Count(size_t k, long long def, long long lo, long long hi, const char* what) const
  {
    const long long v = k < this->Tokens.size() ? this->Int(k, what) : def;
    if (v < lo || v > hi)
    {
      this->FailHere(std::string("expected ") + what + " in [" + std::to_string(lo) + ", " +
        std::to_string(hi) + "], found " + std::to_string(v));
    }
    return v;
  }

  /// Checks the running index of item i (base 0 or 1 set by the first item).
  void Index(long long i, long long& base, const char* item) const
  {
    const long long v = this->Int(0, "index");
    if (i == 0)
    {
      if (v != 0 && v != 1)
      {
        this->FailHere(std::string("expected the first ") + item + " index to be 0 or 1, found " +
          std::to_string(v));
      }
      base = v;
    }
    else if (v != base + i)
    {
      this->FailHere(std::string("expected ") + item + " index " + std::to_string(base + i) +
        ", found " + std::to_string(v));
    }
  }

  std::string Path;
  std::ifstream In;
  long Line = 0;
  std::vector<std::string> Tokens;
  std::vector<std::string> Comments;
};

/// Reserve at most a modest amount up front: a garbage header must not allocate gigabytes.
vtkIdType Reserve(long long n)
{
  return static_cast<vtkIdType>(std::min<long long>(n, 1 << 20));
}

/// Array names from a "# point_arrays: a/1 b/3" comment, when they add up to `count` values.
std::vector<std::pair<std::string, int>> ArrayNames(
  const std::vector<std::string>& comments, const std::string& key, long long count)
{
  std::vector<std::pair<std::string, int>> names;
  for (const std::string& c : comments)
  {
    std::istringstream ss(c);
    std::string k;
    if (!(ss >> k) || k != key)
    {
      continue;
    }
    names.clear();
    long long total = 0;
    std::string t;
    while (ss >> t)
    {
      const size_t slash = t.rfind('/');
      const int nc = slash == std::string::npos ? 1 : std::atoi(t.c_str() + slash + 1);
      if (nc < 1 || nc > 64)
      {
        names.clear();
        break;
      }
      names.emplace_back(t.substr(0, slash), nc);
      total += nc;
    }
    if (total == count)
    {
      return names;
    }
    names.clear();
  }
  return names;
}

/// Attribute values (n values per item, item-major) into named double arrays.
void AddAttributes(vtkFieldData* fd, const std::vector<double>& values, long long n,
  const std::vector<std::pair<std::string, int>>& names, const std::string& fallback)
{
  if (n == 0)
  {
    return;
  }
  const vtkIdType items = static_cast<vtkIdType>(values.size() / static_cast<size_t>(n));
  std::vector<std::pair<std::string, int>> groups = names;
  if (groups.empty())
  {
    for (long long k = 0; k < n; ++k)
    {
      groups.emplace_back(n == 1 ? fallback : fallback + "_" + std::to_string(k), 1);
    }
  }
  long long first = 0;
  for (const auto& g : groups)
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(g.first.c_str());
    a->SetNumberOfComponents(g.second);
    a->SetNumberOfTuples(items);
    for (vtkIdType i = 0; i < items; ++i)
    {
      for (int c = 0; c < g.second; ++c)
      {
        a->SetTypedComponent(i, c, values[static_cast<size_t>(i * n + first + c)]);
      }
    }
    fd->AddArray(a);
    first += g.second;
  }
}
/// The points of a .node file: how many, the index of the first and the file.
struct NodeRange
{
  long long Count = 0;
  long long Base = 0;
  std::string Path;
};

/// Read the .node file `path` into the points and point data of `grid` (throws ParseError).
NodeRange ReadNodes(const std::string& path, vtkUnstructuredGrid* grid, vtkObject* self)
{
  NodeRange nodes;
  TetGenFile node;
  if (!node.Open(path))
  {
    node.Fail("cannot open the file");
  }
  node.Require("the header <#points> <dimension> <#attributes> <#boundary markers>");
  if (node.Tokens.size() > 4)
  {
    node.ExpectCount(4, "#points, dimension, #attributes, #boundary markers");
  }
  const long long np = node.Count(0, 0, 0, std::numeric_limits<int>::max() - 1, "#points");
  if (np == 0)
  {
    node.FailHere(
      "0 points: the points are in a .poly or .smesh file, which this reader does not read");
  }
  node.Count(1, 3, 3, 3, "dimension");
  const long long na = node.Count(2, 0, 0, 1000, "#attributes");
  const long long nm = node.Count(3, 0, 0, 1, "#boundary markers");
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->Allocate(Reserve(np));
  std::vector<double> attr;
  vtkNew<vtkIntArray> markers;
  markers->SetName("boundary_marker");
  const size_t nodeValues = static_cast<size_t>(4 + na + nm);
  const std::string nodeWhat = "index, x, y, z" +
    (na ? ", " + std::to_string(na) + " attribute(s)" : std::string()) + (nm ? ", marker" : "");
  for (long long i = 0; i < np; ++i)
  {
    node.Require("point " + std::to_string(i + nodes.Base) + " of " + std::to_string(np));
    node.ExpectCount(nodeValues, nodeWhat);
    node.Index(i, nodes.Base, "point");
    pts->InsertNextPoint(node.Real(1, "(x)"), node.Real(2, "(y)"), node.Real(3, "(z)"));
    for (long long a = 0; a < na; ++a)
    {
      attr.push_back(node.Real(static_cast<size_t>(4 + a), "(attribute)", false));
    }
    if (nm)
    {
      markers->InsertNextValue(static_cast<int>(node.Int(nodeValues - 1, "(boundary marker)")));
    }
  }
  if (node.Next())
  {
    vtkWarningWithObjectMacro(self, << node.Path << ": line " << node.Line << ": values after the "
                                    << np << " points announced in the header are ignored.");
  }
  grid->SetPoints(pts);
  AddAttributes(
    grid->GetPointData(), attr, na, ArrayNames(node.Comments, "point_arrays:", na), "attribute");
  if (nm)
  {
    grid->GetPointData()->AddArray(markers);
  }
  nodes.Count = np;
  nodes.Path = node.Path;
  return nodes;
}

/// Read the open .ele file into the tets and cell data of `grid` (throws ParseError).
void ReadElements(
  TetGenFile& ele, const NodeRange& nodes, vtkUnstructuredGrid* grid, vtkObject* self)
{
  ele.Require("the header <#tetrahedra> <nodes per tetrahedron> <#region attributes>");
  if (ele.Tokens.size() > 3)
  {
    ele.ExpectCount(3, "#tetrahedra, nodes per tetrahedron, #region attributes");
  }
  const long long nt = ele.Count(0, 0, 0, std::numeric_limits<int>::max(), "#tetrahedra");
  const long long nc = ele.Count(1, 4, 4, 10, "nodes per tetrahedron");
  if (nc != 4 && nc != 10)
  {
    ele.FailHere("expected 4 or 10 nodes per tetrahedron, found " + std::to_string(nc));
  }
  const long long nr = ele.Count(2, 0, 0, 1000, "#region attributes");
  vtkNew<vtkCellArray> cells;
  cells->AllocateEstimate(Reserve(nt), 4);
  std::vector<double> region;
  long long tbase = 0;
  const size_t eleValues = static_cast<size_t>(1 + nc + nr);
  const std::string eleWhat = "index, " + std::to_string(nc) + " nodes" +
    (nr ? ", " + std::to_string(nr) + " region attribute(s)" : std::string());
  for (long long t = 0; t < nt; ++t)
  {
    ele.Require("tetrahedron " + std::to_string(t + tbase) + " of " + std::to_string(nt));
    ele.ExpectCount(eleValues, eleWhat);
    ele.Index(t, tbase, "tetrahedron");
    vtkIdType ids[4];
    for (long long k = 0; k < nc; ++k)
    {
      const long long v = ele.Int(static_cast<size_t>(1 + k), "(node index)");
      if (v < nodes.Base || v >= nodes.Base + nodes.Count)
      {
        ele.FailHere("node index " + std::to_string(v) + " of tetrahedron " +
          std::to_string(t + tbase) + " is out of range: expected " + std::to_string(nodes.Base) +
          " to " + std::to_string(nodes.Base + nodes.Count - 1) + " (the points of " + nodes.Path +
          ")");
      }
      if (k < 4)
      {
        ids[k] = static_cast<vtkIdType>(v - nodes.Base);
      }
    }
    cells->InsertNextCell(4, ids);
    for (long long a = 0; a < nr; ++a)
    {
      region.push_back(ele.Real(static_cast<size_t>(1 + nc + a), "(region attribute)", false));
    }
  }
  if (ele.Next())
  {
    vtkWarningWithObjectMacro(self, << ele.Path << ": line " << ele.Line << ": values after the "
                                    << nt << " tetrahedra announced in the header are ignored.");
  }
  if (nc == 10)
  {
    vtkWarningWithObjectMacro(
      self, << ele.Path << ": 10-node (second-order) tetrahedra: only the 4 corners are kept.");
  }
  grid->SetCells(VTK_TETRA, cells);
  AddAttributes(
    grid->GetCellData(), region, nr, ArrayNames(ele.Comments, "cell_arrays:", nr), "region");
}

/// Read the open .face file into the field data of `grid` (throws ParseError).
void ReadFaceList(TetGenFile& face, const NodeRange& nodes, vtkUnstructuredGrid* grid)
{
  face.Require("the header <#faces> <#boundary markers>");
  const long long nf = face.Count(0, 0, 0, std::numeric_limits<int>::max(), "#faces");
  const long long fm = face.Count(1, 0, 0, 1, "#boundary markers");
  vtkNew<vtkIdTypeArray> fp;
  fp->SetName("face_points");
  fp->SetNumberOfComponents(3);
  fp->Allocate(3 * Reserve(nf));
  vtkNew<vtkIntArray> fmark;
  fmark->SetName("face_marker");
  long long fbase = 0;
  for (long long f = 0; f < nf; ++f)
  {
    face.Require("face " + std::to_string(f + fbase) + " of " + std::to_string(nf));
    // -nn adds the two adjacent tetrahedra after the marker.
    if (face.Tokens.size() != static_cast<size_t>(4 + fm) &&
      face.Tokens.size() != static_cast<size_t>(6 + fm))
    {
      face.ExpectCount(
        static_cast<size_t>(4 + fm), fm ? "index, 3 nodes, marker" : "index, 3 nodes");
    }
    face.Index(f, fbase, "face");
    vtkIdType ids[3];
    for (int k = 0; k < 3; ++k)
    {
      const long long v = face.Int(static_cast<size_t>(1 + k), "(node index)");
      if (v < nodes.Base || v >= nodes.Base + nodes.Count)
      {
        face.FailHere("node index " + std::to_string(v) + " of face " + std::to_string(f + fbase) +
          " is out of range: expected " + std::to_string(nodes.Base) + " to " +
          std::to_string(nodes.Base + nodes.Count - 1));
      }
      ids[k] = static_cast<vtkIdType>(v - nodes.Base);
    }
    fp->InsertNextTypedTuple(ids);
    if (fm)
    {
      fmark->InsertNextValue(static_cast<int>(face.Int(4, "(boundary marker)")));
    }
  }
  grid->GetFieldData()->AddArray(fp);
  if (fm)
  {
    grid->GetFieldData()->AddArray(fmark);
  }
}
} // namespace

std::string vtkTetGenReader::GetBaseName() const
{
  std::string name = this->FileName ? this->FileName : "";
  for (const char* ext : { ".node", ".ele", ".face" })
  {
    if (EndsWith(name, ext))
    {
      name.resize(name.size() - std::string(ext).size());
      break;
    }
  }
  return name;
}

int vtkTetGenReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No FileName set.");
    return 0;
  }
  const std::string base = this->GetBaseName();
  vtkNew<vtkUnstructuredGrid> grid;
  try
  {
    const NodeRange nodes = ReadNodes(base + ".node", grid, this);
    TetGenFile ele;
    if (!ele.Open(base + ".ele"))
    {
      vtkWarningMacro(<< "No " << base << ".ele file: the output has points and no cells.");
    }
    else
    {
      ReadElements(ele, nodes, grid, this);
    }
    TetGenFile face; // optional
    if (this->ReadFaces && face.Open(base + ".face"))
    {
      ReadFaceList(face, nodes, grid);
    }
  }
  catch (const ParseError& e)
  {
    vtkErrorMacro(<< e.Message);
    output->Initialize();
    return 0;
  }
  catch (const std::bad_alloc&)
  {
    vtkErrorMacro(<< base << ": out of memory while reading.");
    output->Initialize();
    return 0;
  }
  output->ShallowCopy(grid);
  return 1;
}

void vtkTetGenReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "ReadFaces: " << this->ReadFaces << "\n";
}
