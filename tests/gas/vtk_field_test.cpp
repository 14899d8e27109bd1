// Gas fields from VTK files and OpenFOAM cases (gas/vtk_field.hpp), in a
// build with VTK only. Every dataset is written here with VTK's own writers
// (or, for OpenFOAM, as the ASCII files of a case): linear fields come back
// exactly in every format, across faces the velocity is continuous, the
// transform keys act as on the CSV, image data takes the CSV's own grid path
// (bit-identical), and bad files give errors that name key, value and what is
// allowed.
#include "dedstream/gas/vtk_field.hpp"

#include <gtest/gtest.h>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataSetWriter.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkRectilinearGrid.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridWriter.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLRectilinearGridWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include <fmt/format.h>

#include "dedstream/core/input_error.hpp"
#include "dedstream/io/results.hpp"
#include "dedstream/model/presets.hpp"
#include "dedstream/simulation.hpp"

using namespace dedstream;
namespace fs = std::filesystem;

namespace {

using Field = std::function<Vec3(const Vec3&)>;

// u = A x + b (A with every entry set, not symmetric), in m/s for x in metres.
Vec3 linear(const Vec3& x) {
    return {1.5 + 800 * x.x - 300 * x.y + 120 * x.z, -2.0 + 250 * x.x + 500 * x.y - 700 * x.z,
            7.0 - 100 * x.x + 900 * x.y + 400 * x.z};
}

// A field whose gradient differs from cell to cell (so that continuity across faces means something).
Vec3 curved(const Vec3& x) {
    return {std::sin(700 * x.x) + 3e5 * x.y * x.z, 1e5 * x.x * x.x - 2.0, std::cos(500 * x.z) + 1e3 * x.y};
}

fs::path temp_dir() {
    const fs::path d = fs::temp_directory_path() / "dedstream_vtk_field_test";
    fs::create_directories(d);
    return d;
}

vtkNew<vtkDoubleArray> velocity_array(const char* name) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfComponents(3);
    return a;
}

void add_point_field(vtkDataSet* ds, const Field& f, const char* name = "U") {
    auto a = velocity_array(name);
    a->SetNumberOfTuples(ds->GetNumberOfPoints());
    for (vtkIdType i = 0; i < ds->GetNumberOfPoints(); ++i) {
        double p[3];
        ds->GetPoint(i, p);
        const Vec3 u = f({p[0], p[1], p[2]});
        a->SetTuple3(i, u.x, u.y, u.z);
    }
    ds->GetPointData()->AddArray(a);
}

// A block of n^3 cells of side h from `origin`: the image, and the same nodes as explicit points.
constexpr int kN = 6;
constexpr double kH = 1e-3;
const Vec3 kOrigin{-3e-3, -2.5e-3, -1e-3};
Vec3 node(int i, int j, int k) { return {kOrigin.x + kH * i, kOrigin.y + kH * j, kOrigin.z + kH * k}; }
vtkIdType node_id(int i, int j, int k) { return i + (kN + 1) * (j + (kN + 1) * k); }

vtkNew<vtkImageData> image(const Field& f) {
    vtkNew<vtkImageData> im;
    im->SetDimensions(kN + 1, kN + 1, kN + 1);
    im->SetOrigin(kOrigin.x, kOrigin.y, kOrigin.z);
    im->SetSpacing(kH, kH, kH);
    add_point_field(im, f);
    return im;
}

// Hexahedra, or each cube as the six tetrahedra around its diagonal (Kuhn: the faces match between cubes);
// the tetrahedral mesh's inner nodes are moved off the grid, so that its cells are of every shape.
vtkNew<vtkUnstructuredGrid> cells(const Field& f, bool tetrahedra) {
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    for (int k = 0; k <= kN; ++k)
        for (int j = 0; j <= kN; ++j)
            for (int i = 0; i <= kN; ++i) {
                Vec3 p = node(i, j, k);
                const bool inner = i > 0 && i < kN && j > 0 && j < kN && k > 0 && k < kN;
                if (tetrahedra && inner)
                    p += Vec3{std::sin(1.0 + i * 7 + j * 3 + k), std::sin(2.0 + i + j * 5 + k * 2),
                              std::sin(3.0 + i * 2 + j + k * 11)} *
                         (0.15 * kH);
                points->InsertNextPoint(p.x, p.y, p.z);
            }
    vtkNew<vtkUnstructuredGrid> grid;
    grid->SetPoints(points);
    for (int k = 0; k < kN; ++k)
        for (int j = 0; j < kN; ++j)
            for (int i = 0; i < kN; ++i) {
                const auto corner = [&](int di, int dj, int dk) { return node_id(i + di, j + dj, k + dk); };
                if (!tetrahedra) {
                    const vtkIdType hex[8] = {corner(0, 0, 0), corner(1, 0, 0), corner(1, 1, 0), corner(0, 1, 0),
                                              corner(0, 0, 1), corner(1, 0, 1), corner(1, 1, 1), corner(0, 1, 1)};
                    grid->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
                    continue;
                }
                const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
                for (const auto& perm : perms) {
                    int at[3] = {0, 0, 0};
                    vtkIdType tet[4];
                    tet[0] = corner(0, 0, 0);
                    for (int s = 0; s < 3; ++s) {
                        at[perm[s]] = 1;
                        tet[s + 1] = corner(at[0], at[1], at[2]);
                    }
                    grid->InsertNextCell(VTK_TETRA, 4, tet);
                }
            }
    add_point_field(grid, f);
    return grid;
}

std::string write_xml_image(vtkImageData* im, const std::string& name) {
    const std::string path = (temp_dir() / name).string();
    vtkNew<vtkXMLImageDataWriter> w;
    w->SetFileName(path.c_str());
    w->SetInputData(im);
    EXPECT_EQ(w->Write(), 1);
    return path;
}

std::string write_xml_cells(vtkUnstructuredGrid* g, const std::string& name) {
    const std::string path = (temp_dir() / name).string();
    vtkNew<vtkXMLUnstructuredGridWriter> w;
    w->SetFileName(path.c_str());
    w->SetInputData(g);
    EXPECT_EQ(w->Write(), 1);
    return path;
}

std::string write_legacy(vtkDataSet* ds, const std::string& name) {
    const std::string path = (temp_dir() / name).string();
    vtkNew<vtkDataSetWriter> w;
    w->SetFileName(path.c_str());
    w->SetInputData(ds);
    w->SetFileTypeToBinary();  // binary: the points' doubles exact (ASCII keeps 6 digits of the header's numbers)
    EXPECT_EQ(w->Write(), 1);
    return path;
}

std::string write_rectilinear(const Field& f, const std::string& name) {
    vtkNew<vtkRectilinearGrid> g;
    g->SetDimensions(kN + 1, kN + 1, kN + 1);
    vtkNew<vtkDoubleArray> xs, ys, zs;
    for (int i = 0; i <= kN; ++i) {
        // Uneven spacing: a rectilinear grid is read as cells, not as the CSV's regular grid.
        const double s = kH * (i + 0.3 * std::sin(i * 1.7) * (i > 0 && i < kN));
        xs->InsertNextValue(kOrigin.x + s);
        ys->InsertNextValue(kOrigin.y + s);
        zs->InsertNextValue(kOrigin.z + s);
    }
    g->SetXCoordinates(xs);
    g->SetYCoordinates(ys);
    g->SetZCoordinates(zs);
    add_point_field(g, f);
    const std::string path = (temp_dir() / name).string();
    vtkNew<vtkXMLRectilinearGridWriter> w;
    w->SetFileName(path.c_str());
    w->SetInputData(g);
    EXPECT_EQ(w->Write(), 1);
    return path;
}

// ---- A tiny OpenFOAM case: kN^3 hexahedra as polyMesh, cell values of f in 0/U, and of `later` in 1/U.
std::string foam_header(const char* cls, const char* location, const char* object) {
    return fmt::format(
        "FoamFile\n{{\n    version 2.0;\n    format ascii;\n    class {};\n    location \"{}\";\n    object {};\n}}\n",
        cls, location, object);
}

std::string foam_vec(const Vec3& v) { return fmt::format("({:.17g} {:.17g} {:.17g})", v.x, v.y, v.z); }

std::string write_openfoam_case(const std::string& name, const Field& at_zero, const Field& latest) {
    const fs::path dir = temp_dir() / name;
    fs::remove_all(dir);
    fs::create_directories(dir / "system");
    fs::create_directories(dir / "constant" / "polyMesh");
    std::ofstream(dir / "system" / "controlDict")
        << foam_header("dictionary", "system", "controlDict")
        << "application simpleFoam;\nstartFrom latestTime;\nstartTime 0;\nstopAt endTime;\nendTime 1;\ndeltaT 1;\n"
           "writeControl timeStep;\nwriteInterval 1;\n";
    const fs::path mesh = dir / "constant" / "polyMesh";
    std::ofstream pts(mesh / "points");
    pts << foam_header("vectorField", "constant/polyMesh", "points") << (kN + 1) * (kN + 1) * (kN + 1) << "\n(\n";
    for (int k = 0; k <= kN; ++k)
        for (int j = 0; j <= kN; ++j)
            for (int i = 0; i <= kN; ++i) pts << foam_vec(node(i, j, k)) << "\n";
    pts << ")\n";
    const auto cell = [](int i, int j, int k) { return i + kN * (j + kN * k); };
    // A face of cell (i, j, k) towards +axis (the plane at its upper side), its normal along +axis.
    const auto upper_face = [](int axis, int i, int j, int k) {
        int a[3] = {i, j, k};
        a[axis] += 1;
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;  // e_u x e_v = e_axis
        std::array<vtkIdType, 4> f{};
        const int du[4] = {0, 1, 1, 0}, dv[4] = {0, 0, 1, 1};
        for (int n = 0; n < 4; ++n) {
            int b[3] = {a[0], a[1], a[2]};
            b[u] += du[n];
            b[v] += dv[n];
            f[static_cast<std::size_t>(n)] = node_id(b[0], b[1], b[2]);
        }
        return f;
    };
    std::vector<std::array<vtkIdType, 4>> faces;
    std::vector<int> owner, neighbour;
    for (int k = 0; k < kN; ++k)
        for (int j = 0; j < kN; ++j)
            for (int i = 0; i < kN; ++i)
                for (int axis = 0; axis < 3; ++axis) {
                    int n[3] = {i, j, k};
                    if (++n[axis] >= kN) continue;
                    faces.push_back(upper_face(axis, i, j, k));
                    owner.push_back(cell(i, j, k));
                    neighbour.push_back(cell(n[0], n[1], n[2]));
                }
    const std::size_t internal = faces.size();
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side)
            for (int p = 0; p < kN; ++p)
                for (int q = 0; q < kN; ++q) {
                    int c[3];
                    c[axis] = side ? kN - 1 : 0;
                    c[(axis + 1) % 3] = p;
                    c[(axis + 2) % 3] = q;
                    auto f = upper_face(axis, c[0], c[1], c[2]);
                    if (!side) {  // the lower side: the plane below, the normal reversed (outwards)
                        int b[3] = {c[0], c[1], c[2]};
                        b[axis] -= 1;
                        f = upper_face(axis, b[0], b[1], b[2]);
                        std::reverse(f.begin(), f.end());
                    }
                    faces.push_back(f);
                    owner.push_back(cell(c[0], c[1], c[2]));
                }
    std::ofstream fout(mesh / "faces");
    fout << foam_header("faceList", "constant/polyMesh", "faces") << faces.size() << "\n(\n";
    for (const auto& f : faces) fout << "4(" << f[0] << ' ' << f[1] << ' ' << f[2] << ' ' << f[3] << ")\n";
    fout << ")\n";
    std::ofstream oout(mesh / "owner");
    oout << foam_header("labelList", "constant/polyMesh", "owner") << owner.size() << "\n(\n";
    for (int o : owner) oout << o << "\n";
    oout << ")\n";
    std::ofstream nout(mesh / "neighbour");
    nout << foam_header("labelList", "constant/polyMesh", "neighbour") << neighbour.size() << "\n(\n";
    for (int n : neighbour) nout << n << "\n";
    nout << ")\n";
    std::ofstream(mesh / "boundary") << foam_header("polyBoundaryMesh", "constant/polyMesh", "boundary")
                                     << "1\n(\n    walls\n    {\n        type wall;\n        nFaces "
                                     << faces.size() - internal << ";\n        startFace " << internal
                                     << ";\n    }\n)\n";
    const auto face_centre = [&](std::size_t f) {
        Vec3 c{};
        for (vtkIdType n : faces[f]) {
            const int i = static_cast<int>(n % (kN + 1)), j = static_cast<int>(n / (kN + 1) % (kN + 1)),
                      k = static_cast<int>(n / ((kN + 1) * (kN + 1)));
            c += node(i, j, k) * 0.25;
        }
        return c;
    };
    for (const auto& [time, f] : {std::pair<std::string, Field>{"0", at_zero}, {"1", latest}}) {
        fs::create_directories(dir / time);
        std::ofstream u(dir / time / "U");
        u << foam_header("volVectorField", time.c_str(), "U") << "dimensions [0 1 -1 0 0 0 0];\n"
          << "internalField nonuniform List<vector>\n"
          << kN * kN * kN << "\n(\n";
        for (int k = 0; k < kN; ++k)
            for (int j = 0; j < kN; ++j)
                for (int i = 0; i < kN; ++i) u << foam_vec(f(node(i, j, k) + Vec3{0.5, 0.5, 0.5} * kH)) << "\n";
        u << ");\nboundaryField\n{\n    walls\n    {\n        type fixedValue;\n        value nonuniform "
             "List<vector>\n"
          << faces.size() - internal << "\n(\n";
        for (std::size_t b = internal; b < faces.size(); ++b) u << foam_vec(f(face_centre(b))) << "\n";
        u << ");\n    }\n}\n";
    }
    return dir.string();
}

// Deterministic points inside the block, at least `margin` cells from its sides.
std::vector<Vec3> inner_points(int count, double margin) {
    std::vector<Vec3> out;
    std::uint64_t s = 12345;
    const auto next = [&] {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        return static_cast<double>(s >> 11) / 9007199254740992.0;
    };
    for (int n = 0; n < count; ++n) {
        const double a = next(), b = next(), c = next();
        const double span = kH * (kN - 2 * margin);
        out.push_back(kOrigin + Vec3{margin * kH + a * span, margin * kH + b * span, margin * kH + c * span});
    }
    return out;
}

void expect_exact(const gas::FieldFlow& flow, const Field& f, const std::vector<Vec3>& points, const char* what,
                  double relative = 1e-12) {
    for (const Vec3& p : points) {
        const Vec3 u = flow.velocity(p), want = f(p);
        const double scale = relative * std::max(1.0, norm(want));
        EXPECT_NEAR(u.x, want.x, scale) << what;
        EXPECT_NEAR(u.y, want.y, scale) << what;
        EXPECT_NEAR(u.z, want.z, scale) << what;
    }
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST(VtkField, LinearFieldsAreExactInEveryFormat) {
    const model::Gas g;
    const auto points = inner_points(60, 0.0);
    const auto vti = gas::read_vtk_field(write_xml_image(image(linear), "lin.vti"), g);
    EXPECT_NE(dynamic_cast<const gas::GridFlow*>(vti.get()), nullptr);  // image data: the CSV's grid path
    expect_exact(*vti, linear, points, ".vti");
    const auto legacy_image = gas::read_vtk_field(write_legacy(image(linear), "lin_image.vtk"), g);
    EXPECT_NE(dynamic_cast<const gas::GridFlow*>(legacy_image.get()), nullptr);
    expect_exact(*legacy_image, linear, points, "legacy structured points");
    for (bool tets : {false, true}) {
        const auto grid = cells(linear, tets);
        const auto xml = gas::read_vtk_field(write_xml_cells(grid, tets ? "lin_tet.vtu" : "lin_hex.vtu"), g);
        EXPECT_EQ(dynamic_cast<const gas::GridFlow*>(xml.get()), nullptr);  // cells: located and interpolated
        expect_exact(*xml, linear, points, tets ? ".vtu tetrahedra" : ".vtu hexahedra");
        const auto legacy = gas::read_vtk_field(write_legacy(grid, tets ? "lin_tet.vtk" : "lin_hex.vtk"), g);
        expect_exact(*legacy, linear, points, tets ? "legacy tetrahedra" : "legacy hexahedra");
    }
    expect_exact(*gas::read_vtk_field(write_rectilinear(linear, "lin.vtr"), g), linear, points, ".vtr");
    // OpenFOAM: cell-centre values made point values by the reader; exact where a point's cells are all
    // around it (one cell from the boundary), and the latest time is read. VTK 9.1's reader interpolates
    // cell to point in single precision (even with Use64BitFloats): 2e-7 relative.
    const std::string foam = write_openfoam_case("lin_foam", curved, linear);
    expect_exact(*gas::read_vtk_field(foam, g), linear, inner_points(40, 1.0), "OpenFOAM case", 2e-7);
    std::ofstream(fs::path(foam) / "case.foam");
    expect_exact(*gas::read_vtk_field(foam + "/case.foam", g), linear, inner_points(10, 1.0), "a .foam file", 2e-7);
}

TEST(VtkField, ContinuousAcrossCellFaces) {
    const model::Gas g;
    const auto hex = gas::read_vtk_field(write_xml_cells(cells(curved, false), "curved_hex.vtu"), g);
    auto tet_grid = cells(curved, true);
    const auto tet = gas::read_vtk_field(write_xml_cells(tet_grid, "curved_tet.vtu"), g);
    const double gradient = 3e5 * 3e-3 + 1e3;  // a bound on |grad u| of `curved` over the block
    const double gap = 1e-9;
    // Across a hexahedron face (the node plane x = node(3).x), and across the face that two of cube
    // (1, 1, 1)'s tetrahedra share (its nodes 000, 110, 111; the inner nodes are moved off the grid).
    const Vec3 on_hex_face{node(3, 0, 0).x, kOrigin.y + 2.37 * kH, kOrigin.z + 4.61 * kH};
    const auto at = [&](int i, int j, int k) {
        double p[3];
        tet_grid->GetPoint(node_id(i, j, k), p);
        return Vec3{p[0], p[1], p[2]};
    };
    const Vec3 t0 = at(1, 1, 1), t1 = at(2, 2, 1), t2 = at(2, 2, 2);
    const Vec3 on_tet_face = (t0 + t1 + t2) * (1.0 / 3.0);
    const Vec3 tet_normal = cross(t1 - t0, t2 - t0);
    for (const auto& [flow, at, normal] :
         {std::tuple{hex.get(), on_hex_face, Vec3{1, 0, 0}}, std::tuple{tet.get(), on_tet_face, tet_normal}}) {
        const Vec3 n = normal * (1.0 / norm(normal));
        const Vec3 a = flow->velocity(at - n * (gap / 2)), b = flow->velocity(at + n * (gap / 2));
        EXPECT_LE(norm(a - b), 10 * gap * gradient);
        // The cells on either side have different gradients: a step of 1 um across shows it.
        const Vec3 far_a = flow->velocity(at - n * 1e-6), far_b = flow->velocity(at + n * 1e-6);
        EXPECT_GT(norm((far_b - b) - (a - far_a)), 1e-9);
    }
}

TEST(VtkField, TransformKeysMovePointsAndVectors) {
    model::Gas g;
    g.field_length_unit_m = 1e-3;       // the file is in mm
    g.field_axes = {"+y", "-x", "+z"};  // dedstream x = field y, dedstream y = -field x
    g.field_origin_m = {1e-3, -0.5e-3, 2e-3};
    // The file: coordinates in mm, the velocity `linear` of the field's own point (in m) in the field's axes.
    const auto in_mm = [](const Vec3& x_mm) { return linear(x_mm * 1e-3); };
    const auto scaled = [](vtkDataSet* ds) {
        if (auto* im = vtkImageData::SafeDownCast(ds)) {
            im->SetOrigin(kOrigin.x * 1e3, kOrigin.y * 1e3, kOrigin.z * 1e3);
            im->SetSpacing(kH * 1e3, kH * 1e3, kH * 1e3);
        } else {
            auto* pts = vtkPointSet::SafeDownCast(ds)->GetPoints();
            for (vtkIdType i = 0; i < pts->GetNumberOfPoints(); ++i) {
                double p[3];
                pts->GetPoint(i, p);
                pts->SetPoint(i, p[0] * 1e3, p[1] * 1e3, p[2] * 1e3);
            }
        }
        ds->GetPointData()->RemoveArray("U");
    };
    auto im = image(linear);
    scaled(im);
    add_point_field(im, in_mm);
    auto tet = cells(linear, true);
    scaled(tet);
    add_point_field(tet, in_mm);
    const auto flows = {gas::read_vtk_field(write_xml_image(im, "mm.vti"), g),
                        gas::read_vtk_field(write_xml_cells(tet, "mm_tet.vtu"), g)};
    for (const auto& flow : flows)
        for (const Vec3& f : inner_points(30, 0.0)) {
            // The field's point f (m) is dedstream's p = R f + origin, R: x <- f.y, y <- -f.x, z <- f.z.
            const Vec3 p{f.y + 1e-3, -f.x - 0.5e-3, f.z + 2e-3};
            const Vec3 uf = linear(f), want{uf.y, -uf.x, uf.z};
            const Vec3 u = flow->velocity(p);
            EXPECT_NEAR(u.x, want.x, 1e-12 * norm(want));
            EXPECT_NEAR(u.y, want.y, 1e-12 * norm(want));
            EXPECT_NEAR(u.z, want.z, 1e-12 * norm(want));
        }
}

TEST(VtkField, OutsideIsStillGasOrAnError) {
    model::Gas g;
    const std::string path = write_xml_cells(cells(linear, true), "outside_tet.vtu");
    const Vec3 beyond = kOrigin + Vec3{-0.1, 0.5, 0.5} * kH;
    const Vec3 inside = kOrigin + Vec3{0.1, 0.5, 0.5} * kH;
    const auto still = gas::read_vtk_field(path, g);
    EXPECT_FALSE(still->covers(beyond));
    EXPECT_TRUE(still->covers(inside));
    EXPECT_EQ(norm(still->velocity(beyond)), 0.0);
    g.outside_error = true;
    const auto strict = gas::read_vtk_field(path, g);
    EXPECT_NO_THROW(strict->velocity(inside));
    EXPECT_NE(error_of([&] { strict->velocity(beyond); }).find("gas.outside = \"error\""), std::string::npos);
}

// max_speed_m_s bounds every velocity (the fast engine's touch predictions rely on it).
TEST(VtkField, MaxSpeedBoundsEveryVelocity) {
    const model::Gas g;
    const auto flow = gas::read_vtk_field(write_xml_cells(cells(curved, true), "bound_tet.vtu"), g);
    double top = 0.0;
    for (const Vec3& p : inner_points(4000, 0.0)) top = std::max(top, norm(flow->velocity(p)));
    EXPECT_LE(top, flow->max_speed_m_s());
    EXPECT_GT(top, 0.8 * flow->max_speed_m_s());
}

// The engines ask from several threads: each gets the serial answer, to the bit.
TEST(VtkField, SameVelocitiesFromManyThreads) {
    const model::Gas g;
    const auto flow = gas::read_vtk_field(write_xml_cells(cells(curved, true), "threads_tet.vtu"), g);
    const auto points = inner_points(3000, 0.0);
    std::vector<Vec3> serial;
    for (const Vec3& p : points) serial.push_back(flow->velocity(p));
    std::vector<std::vector<Vec3>> by_thread(4, std::vector<Vec3>(points.size()));
    std::vector<std::thread> threads;
    for (std::size_t t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            for (std::size_t k = 0; k < points.size(); ++k) {
                const std::size_t i = (k * 7 + t * 101) % points.size();  // each thread its own order
                by_thread[t][i] = flow->velocity(points[i]);
            }
        });
    for (auto& th : threads) th.join();
    for (const auto& got : by_thread)
        for (std::size_t i = 0; i < points.size(); ++i) {
            ASSERT_EQ(got[i].x, serial[i].x);
            ASSERT_EQ(got[i].y, serial[i].y);
            ASSERT_EQ(got[i].z, serial[i].z);
        }
}

// A velocity given on cells only becomes point data by VTK's cell-to-point averaging (README).
TEST(VtkField, CellDataBecomesPointData) {
    const model::Gas g;
    auto hex = cells(linear, false);
    hex->GetPointData()->RemoveArray("U");
    auto a = velocity_array("velocity");
    for (vtkIdType c = 0; c < hex->GetNumberOfCells(); ++c) {
        double b[6];
        hex->GetCellBounds(c, b);
        const Vec3 u = linear({(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2});
        a->InsertNextTuple3(u.x, u.y, u.z);
    }
    hex->GetCellData()->AddArray(a);
    const auto flow = gas::read_vtk_field(write_xml_cells(hex, "cell_data.vtu"), g);  // the only 3-vector array
    // An inner node is the mean of its 8 cells' centre values: exact for a linear field there.
    expect_exact(*flow, linear, {node(2, 3, 4), node(4, 4, 1)}, "cell data");
}

TEST(VtkField, ClearErrors) {
    model::Gas g;
    const auto contains = [](const std::string& message, std::initializer_list<const char*> parts) {
        for (const char* p : parts)
            if (message.find(p) == std::string::npos) return ::testing::AssertionFailure() << message << " lacks " << p;
        return ::testing::AssertionSuccess();
    };
    const std::string dir = temp_dir().string();
    EXPECT_TRUE(contains(error_of([&] { gas::read_vtk_field(dir + "/nope.vtu", g); }),
                         {"gas.field_file = \"", "nope.vtu", "no such file", "allowed"}));
    std::ofstream(dir + "/garbage.vtu") << "<VTKFile type=\"UnstructuredGrid\"><Piece NumberOfPoints=\"3\"";
    EXPECT_TRUE(contains(error_of([&] { gas::read_vtk_field(dir + "/garbage.vtu", g); }),
                         {"gas.field_file = \"", "garbage.vtu", "cannot be read", "allowed"}));
    // The message is the whole report: VTK's logger printed a screenful of its pipeline's errors before it.
    std::ofstream(dir + "/junk.vtu") << "garbage";
    testing::internal::CaptureStderr();
    const std::string junk = error_of([&] { gas::read_vtk_field(dir + "/junk.vtu", g); });
    const std::string printed = testing::internal::GetCapturedStderr();
    EXPECT_TRUE(contains(junk, {"junk.vtu", "cannot be read as a VTK dataset", "allowed"})) << junk;
    EXPECT_EQ(printed, "");
    std::ofstream(dir + "/garbage.vtk") << "# vtk DataFile Version 3.0\nnot a dataset\nASCII\nDATASET WHAT\n";
    EXPECT_TRUE(contains(error_of([&] { gas::read_vtk_field(dir + "/garbage.vtk", g); }),
                         {"gas.field_file = \"", "garbage.vtk", "allowed"}));
    fs::create_directories(dir + "/not_a_case");
    EXPECT_TRUE(contains(error_of([&] { gas::read_vtk_field(dir + "/not_a_case", g); }),
                         {"gas.field_file = \"", "not an OpenFOAM case", "allowed"}));
    // No velocity: only a scalar; then that scalar named; then an array that is not there.
    auto scalar_only = cells(linear, true);
    scalar_only->GetPointData()->RemoveArray("U");
    vtkNew<vtkDoubleArray> p;
    p->SetName("p");
    p->SetNumberOfTuples(scalar_only->GetNumberOfPoints());
    p->Fill(1.0);
    scalar_only->GetPointData()->AddArray(p);
    const std::string scalar_path = write_xml_cells(scalar_only, "scalar_only.vtu");
    EXPECT_TRUE(contains(error_of([&] { gas::read_vtk_field(scalar_path, g); }),
                         {"gas.field_file = \"", "no velocity array", "p (1 component, point data)", "allowed"}));
    g.field_array = "p";
    EXPECT_TRUE(contains(error_of([&] { gas::read_vtk_field(scalar_path, g); }),
                         {"gas.field_array = \"p\"", "1 component", "allowed: a numeric 3-component array"}));
    g.field_array = "W";
    EXPECT_TRUE(contains(error_of([&] { gas::read_vtk_field(scalar_path, g); }),
                         {"gas.field_array = \"W\"", "no such array", "allowed: one of its arrays: p"}));
    g.field_array.clear();
    // Two 3-component arrays, none named U: ambiguous; naming one settles it.
    auto two = cells(linear, false);
    two->GetPointData()->GetArray("U")->SetName("velocity");
    add_point_field(two, curved, "vorticity");
    const std::string two_path = write_xml_cells(two, "two_vectors.vtu");
    EXPECT_TRUE(contains(error_of([&] { gas::read_vtk_field(two_path, g); }),
                         {"several 3-component arrays", "gas.field_array", "vorticity"}));
    g.field_array = "velocity";
    expect_exact(*gas::read_vtk_field(two_path, g), linear, inner_points(5, 0.0), "named array");
    g.field_array.clear();
    // A quadratic cell could overshoot its nodes' speeds: refused.
    vtkNew<vtkUnstructuredGrid> quadratic;
    vtkNew<vtkPoints> qp;
    for (const Vec3& v : {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}, Vec3{0.5, 0, 0},
                          Vec3{0.5, 0.5, 0}, Vec3{0, 0.5, 0}, Vec3{0, 0, 0.5}, Vec3{0.5, 0, 0.5}, Vec3{0, 0.5, 0.5}})
        qp->InsertNextPoint(v.x, v.y, v.z);
    quadratic->SetPoints(qp);
    const vtkIdType q10[10] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
    quadratic->InsertNextCell(VTK_QUADRATIC_TETRA, 10, q10);
    add_point_field(quadratic, linear);
    const std::string quad_path = write_xml_cells(quadratic, "quadratic.vtu");
    EXPECT_TRUE(contains(error_of([&] { gas::read_vtk_field(quad_path, g); }),
                         {"gas.field_file = \"", "VTK cell type 24", "allowed: linear 3D cells"}));
    // A field that does not reach the outlets (the block spans a few mm round the head axis, z <= 5 mm;
    // the outlets lie 4.5 mm off the axis).
    model::Case c = model::default_case();
    c.gas.model = model::GasModel::field;
    c.gas.field_file = write_xml_cells(cells(linear, true), "small_tet.vtu");
    EXPECT_TRUE(contains(error_of([&] { gas::flow_of(c); }),
                         {"gas.field_file = \"", "does not cover the outlets", "in cells"}));
}

// ---- Headers VTK would trust, checked before it reads a byte of data (gas/field_limits.hpp).
namespace {

// A 2 x 2 x 2 image as ASCII XML with the given extent and velocity array type, and `more` arrays.
std::string ascii_vti(const std::string& extent, const std::string& type = "Float64", const std::string& more = "") {
    return fmt::format(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
        "<ImageData WholeExtent=\"{0}\" Origin=\"0 0 0\" Spacing=\"1 1 1\">\n<Piece Extent=\"{0}\">\n"
        "<PointData><DataArray type=\"{1}\" Name=\"U\" NumberOfComponents=\"3\" format=\"ascii\">"
        "0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1</DataArray>{2}</PointData>\n"
        "</Piece>\n</ImageData>\n</VTKFile>\n",
        extent, type, more);
}

// One hexahedron of 8 points as ASCII XML, with the piece's counts and connectivity given.
std::string ascii_vtu(const std::string& points, const std::string& cells, const std::string& connectivity) {
    return fmt::format(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
        "<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n"
        "<PointData><DataArray type=\"Float64\" Name=\"U\" NumberOfComponents=\"3\" format=\"ascii\">"
        "0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1</DataArray></PointData>\n"
        "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">"
        "0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1</DataArray></Points>\n"
        "<Cells><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">{}</DataArray>\n"
        "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">8</DataArray>\n"
        "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">12</DataArray></Cells>\n"
        "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n",
        points, cells, connectivity);
}

std::string write_text(const std::string& name, const std::string& text) {
    const std::string path = (temp_dir() / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

::testing::AssertionResult has_parts(const std::string& message, std::initializer_list<std::string> parts) {
    for (const std::string& p : parts)
        if (message.find(p) == std::string::npos) return ::testing::AssertionFailure() << message << " lacks " << p;
    return ::testing::AssertionSuccess();
}

}  // namespace

// An extent, a point count or an OpenFOAM list claiming 10^11 items ended in std::bad_alloc (exit 1, no file
// named): now the estimate is refused, before VTK allocates, with the file and the machine's limit.
TEST(VtkField, SizesTheHeadersDeclareAreCheckedBeforeVtkAllocates) {
    const model::Gas g;
    const std::string ok = write_text("small.vti", ascii_vti("0 1 0 1 0 1"));
    EXPECT_NO_THROW(gas::read_vtk_field(ok, g));
    const std::string huge = write_text("huge_extent.vti", ascii_vti("0 9999 0 9999 0 999"));
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(huge, g); }),
                          {"gas.field_file = \"" + huge + "\": it declares 1e+11 points", "an estimated",
                           "GB to read (allowed: at most", "this machine's memory"}));
    const std::string points = write_text("huge_points.vtu", ascii_vtu("100000000000", "1", "0 1 2 3 4 5 6 7"));
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(points, g); }), {"it declares 1e+11 points and 1 cells"}));
    // Counts that are no counts: a negative number of cells crashed VTK's reader.
    const std::string negative = write_text("negative_cells.vtu", ascii_vtu("8", "-5", "0 1 2 3 4 5 6 7"));
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(negative, g); }),
                          {"Piece NumberOfCells = \"-5\" (allowed: a whole number"}));
    const std::string reversed = write_text("reversed.vti", ascii_vti("0 -5 0 1 0 1"));
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(reversed, g); }),
                          {"ImageData WholeExtent \"0 -5 0 1 0 1\" (allowed: six whole numbers"}));
    const std::string legacy = write_text("huge.vtk",
                                          "# vtk DataFile Version 3.0\nhuge\nASCII\nDATASET STRUCTURED_POINTS\n"
                                          "DIMENSIONS 100000 100000 10\nORIGIN 0 0 0\nSPACING 1 1 1\n");
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(legacy, g); }), {"huge.vtk\": it declares 1e+11 points"}));
    // An OpenFOAM case whose points file claims 10^11 points.
    const std::string foam = write_openfoam_case("foam_huge", linear, linear);
    const fs::path points_file = fs::path(foam) / "constant" / "polyMesh" / "points";
    std::string text;
    {
        std::ifstream in(points_file);
        text.assign(std::istreambuf_iterator<char>(in), {});
    }
    const std::string count = std::to_string((kN + 1) * (kN + 1) * (kN + 1)) + "\n(";
    ASSERT_NE(text.find(count), std::string::npos);
    text.replace(text.find(count), count.size(), "100000000000\n(");
    std::ofstream(points_file) << text;
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(foam, g); }),
                          {"gas.field_file = \"" + foam + "\": its mesh declares 100000000000 points", "GB to read"}));
    // The limit is the caller's: the small image within 1 MB, not within 1 kB.
    EXPECT_NO_THROW(gas::read_vtk_field(ok, g, 1e6));
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(ok, g, 1e3); }),
                          {"it declares 8 points and 1 cells, an estimated 1.31 kB to read (allowed: at most 1 kB"}));
}

// VTK 9.1's XML reader crashes on a String array whose data is shorter than its header says (a velocity
// typed "String" did): every array must be of a numeric type, checked before the reader runs.
TEST(VtkField, ArraysOfOtherThanNumbersAreRefusedBeforeVtkReadsThem) {
    const model::Gas g;
    const std::string velocity = write_text("string_velocity.vti", ascii_vti("0 1 0 1 0 1", "String"));
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(velocity, g); }),
                          {"gas.field_file = \"" + velocity + "\": the array \"U\" has type \"String\"",
                           "allowed: numeric arrays"}));
    const std::string label =
        write_text("string_label.vti",
                   ascii_vti("0 1 0 1 0 1", "Float64",
                             "<DataArray type=\"String\" Name=\"label\" format=\"ascii\">65 0</DataArray>"));
    EXPECT_TRUE(
        has_parts(error_of([&] { gas::read_vtk_field(label, g); }), {"the array \"label\" has type \"String\""}));
    const std::string bits = write_text("bits.vti", ascii_vti("0 1 0 1 0 1", "Bit"));
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(bits, g); }), {"has type \"Bit\""}));
    const std::string float32 = write_text("float32.vti", ascii_vti("0 1 0 1 0 1", "Float32"));
    EXPECT_NO_THROW(gas::read_vtk_field(float32, g));
}

// A cell naming a point the dataset lacks: 99999 of 8 crashed VTK's cell locator, -5 was accepted and read
// outside the velocities. Every id is checked against the points before VTK's filters or locator see them.
TEST(VtkField, CellsNameOnlyPointsTheDatasetHas) {
    const model::Gas g;
    const std::string ok = write_text("one_hex.vtu", ascii_vtu("8", "1", "0 1 2 3 4 5 6 7"));
    EXPECT_NO_THROW(gas::read_vtk_field(ok, g));
    for (const auto& [name, id] :
         {std::pair<std::string, std::string>{"id_beyond.vtu", "99999"}, {"id_negative.vtu", "-5"}}) {
        const std::string path = write_text(name, ascii_vtu("8", "1", "0 1 2 3 4 5 6 " + id));
        EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(path, g); }),
                              {"gas.field_file = \"" + path + "\": cell 0 names point " + id,
                               "(allowed: point ids from 0 to 7, the dataset's 8 points)"}));
    }
    const std::string legacy = write_text(
        "id_beyond.vtk",
        "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 8 double\n0 0 0 1 0 0 1 1 0 0 1 0 0 0 "
        "1 "
        "1 0 1 1 1 1 0 1 1\nCELLS 1 9\n8 0 1 2 3 4 5 6 99999\nCELL_TYPES 1\n12\nPOINT_DATA 8\nVECTORS U double\n"
        "0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1\n");
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(legacy, g); }), {"cell 0 names point 99999"}));
    // Cell data is made point data through the cells' ids too: checked before that.
    const std::string cell_data = write_text("id_beyond_cell_data.vtu", [] {
        std::string t = ascii_vtu("8", "1", "0 1 2 3 4 5 6 99999");
        const std::string point_data =
            t.substr(t.find("<PointData>"), t.find("</PointData>") + 12 - t.find("<PointData>"));
        t.replace(t.find(point_data), point_data.size(),
                  "<CellData><DataArray type=\"Float64\" Name=\"U\" NumberOfComponents=\"3\" format=\"ascii\">0 0 1"
                  "</DataArray></CellData>");
        return t;
    }());
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(cell_data, g); }), {"cell 0 names point 99999"}));
    // A cell of another number of points than its type's (fuzz_field_file's third finding: two "tetrahedra"
    // of 2 and 6 points gave velocities beyond every node's).
    std::string odd = ascii_vtu("8", "2", "0 1 3 4 1 2 3 6");
    odd.replace(odd.find(">8</DataArray>"), 14, ">2 8</DataArray>");
    odd.replace(odd.find(">12</DataArray>"), 15, ">10 10</DataArray>");
    const std::string odd_path = write_text("tetra_of_2_points.vtu", odd);
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(odd_path, g); }),
                          {"cell 0 of VTK cell type 10 has 2 points (allowed: 4, the points of that type)"}));
    // An OpenFOAM face naming a point beyond the mesh's.
    const std::string foam = write_openfoam_case("foam_bad_face", linear, linear);
    const fs::path faces = fs::path(foam) / "constant" / "polyMesh" / "faces";
    std::string text;
    {
        std::ifstream in(faces);
        text.assign(std::istreambuf_iterator<char>(in), {});
    }
    const std::size_t first = text.find("4(");
    ASSERT_NE(first, std::string::npos);
    text.replace(first + 2, text.find(' ', first) - first - 2, "99999");
    std::ofstream(faces) << text;
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(foam, g); }), {"gas.field_file = \"" + foam + "\""}));
}

// VTK 9.1's legacy reader reads a 4.x cell block's `size` values and then walks its n lists through them
// unchecked: CELLS 8 0 crashed it (found by fuzz_field_file), CELLS 1 2 corrupted its heap. The blocks are
// walked first, ASCII and BINARY; files as VTK writes them (4.2 and 5.1) read as before.
TEST(VtkField, LegacyCellBlocksAreCheckedBeforeVtkWalksThem) {
    const model::Gas g;
    auto hex = cells(linear, false);
    // With more than the velocity, as a CFD export has: a scalar, cell data, field data (all walked over).
    vtkNew<vtkDoubleArray> pressure, volume, time;
    pressure->SetName("p");
    pressure->SetNumberOfTuples(hex->GetNumberOfPoints());
    pressure->Fill(1e5);
    hex->GetPointData()->SetScalars(pressure);
    volume->SetName("V");
    volume->SetNumberOfTuples(hex->GetNumberOfCells());
    volume->Fill(1e-9);
    hex->GetCellData()->AddArray(volume);
    time->SetName("TimeValue");
    time->InsertNextValue(0.25);
    hex->GetFieldData()->AddArray(time);
    for (const bool binary : {false, true}) {
        const std::string path = (temp_dir() / (binary ? "hex42_binary.vtk" : "hex42_ascii.vtk")).string();
        vtkNew<vtkUnstructuredGridWriter> w;  // (vtkDataSetWriter does not pass the file version on)
        w->SetFileName(path.c_str());
        w->SetInputData(hex);
        w->SetFileVersion(vtkDataWriter::VTK_LEGACY_READER_VERSION_4_2);
        if (binary) w->SetFileTypeToBinary();
        ASSERT_EQ(w->Write(), 1);
        expect_exact(*gas::read_vtk_field(path, g), linear, inner_points(10, 0.0), path.c_str(), binary ? 1e-12 : 1e-5);
        if (!binary) continue;
        // The same file with its CELLS size one short.
        std::string bytes;
        {
            std::ifstream in(path, std::ios::binary);
            bytes.assign(std::istreambuf_iterator<char>(in), {});
        }
        const std::string header = fmt::format("CELLS {} {}\n", kN * kN * kN, 9 * kN * kN * kN);
        ASSERT_NE(bytes.find(header), std::string::npos);
        bytes.replace(bytes.find(header), header.size(),
                      fmt::format("CELLS {} {}\n", kN * kN * kN, 9 * kN * kN * kN - 1));
        const std::string cut = write_text("hex42_binary_short.vtk", bytes);
        EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(cut, g); }),
                              {fmt::format("CELLS {} {}: cell {} of {} (8 points) ends past the block's", kN * kN * kN,
                                           9 * kN * kN * kN - 1, kN * kN * kN - 1, kN * kN * kN)}));
    }
    const std::string head =
        "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 8 double\n0 0 0 1 0 0 1 1 0 0 1 0 0 0 "
        "1 1 0 1 1 1 1 0 1 1\n";
    const std::string empty = write_text("cells_8_0.vtk", head + "CELLS 8 0\n1 2 3 4 5 6 7\nCELL_TYPES 1\n12\n");
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(empty, g); }),
                          {"CELLS 8 0: cell 0 of 8 (1 points) ends past the block's 0 values",
                           "allowed: CELLS n size, then n lists \"count id...\" of size values in all"}));
    const std::string short_size =
        write_text("cells_1_2.vtk", head + "CELLS 1 2\n8 0 1 2 3 4 5 6 7\nCELL_TYPES 1\n12\n");
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(short_size, g); }),
                          {"CELLS 1 2: cell 0 of 1 (8 points) ends past the block's 2 values"}));
    const std::string long_size =
        write_text("cells_1_12.vtk", head + "CELLS 1 12\n8 0 1 2 3 4 5 6 7 0 0 0\nCELL_TYPES 1\n12\n");
    EXPECT_TRUE(
        has_parts(error_of([&] { gas::read_vtk_field(long_size, g); }), {"CELLS 1 12: its 1 lists hold 9 values"}));
    const std::string types =
        write_text("cell_types_2.vtk", head + "CELLS 1 9\n8 0 1 2 3 4 5 6 7\nCELL_TYPES 2\n12 12\n");
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(types, g); }), {"CELL_TYPES 2 for 1 cells"}));
    // The fuzzer's own: the keyword is CELLS to VTK by its first five letters.
    const std::string fuzzed = write_text("cells19.vtk", head + "CELLS19  \n8 0 1 2 3 4 5 '6 7\nC1\n0 0 1\n");
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(fuzzed, g); }), {"CELLS19 8 0: cell 0 of 8"}));
    // Its fourth: a FIELD array of a type VTK does not know, which it read on past into a crash; and what
    // the walk cannot follow is refused (a keyword of neither the structure nor the attributes, a file cut
    // within its data).
    const std::string typed = write_text("field_type.vtk", head + "FIELD f 1\nA 1 1 no_type\n0\n");
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(typed, g); }), {"FIELD: data type \"no_type\""}));
    const std::string unknown = write_text("keyword.vtk", head + "FROBNICATE 3\n");
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(unknown, g); }),
                          {"the keyword \"FROBNICATE\" (allowed: a legacy VTK file of DATASET"}));
    const std::string cut_cells = write_text("cells_cut.vtk", head + "CELLS 1 9\n8 0 1 2\n");
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(cut_cells, g); }), {"it ends within CELLS"}));
    // Its fifth: the format line is ASCII to VTK by its first five letters; the file must be walked all the same.
    const std::string format_prefix =
        write_text("format_prefix.vtk",
                   "# vtk DataFile VersionDataArray $.0\nx\nASCIIDataArray\nDATASET UNSTRUCTURED_GRID\nfieldS *!douMMM "
                   "2 1\n0 0 DataArray1\n");
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(format_prefix, g); }), {"data type \"DataArray1\""}));
    // Its second: points cut short, so that VTK reads the next keyword as a coordinate, fails, and reads on.
    const std::string cut_points = write_text(
        "points_short.vtk",
        "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 8 double\n0 0 0 1 0 0 1 0 0 0 1 1 0 1 "
        "1 1 1 0 2 1\nCELLS 1 9\n8 0 1 2 3 4 5 6 7\nCELL_TYPES 1\n12\n");
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(cut_points, g); }),
                          {"POINTS: value 20 of 24 is \"CELLS\" (allowed: 24 numbers after POINTS)"}));
}

// Nodes beyond reach are refused as a CSV's are (within 1 km of dedstream's origin after the transform keys):
// an image of spacing 1e308 was accepted and run (exit 0), points at 1e308 reached the cell locator.
TEST(VtkField, NodesBeyondReachAreRefusedAsACsvsAre) {
    model::Gas g;
    const std::string wide = write_text("spacing_1e308.vti", [] {
        std::string t = ascii_vti("0 1 0 1 0 1");
        t.replace(t.find("Spacing=\"1 1 1\""), 15, "Spacing=\"1e308 1 1\"");
        return t;
    }());
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(wide, g); }),
                          {"spacing_1e308.vti\": the image's nodes reach x = 1e+308 m after the transform keys",
                           "allowed: nodes within 1000 m"}));
    const std::string far = write_text("points_1e308.vtu", [] {
        std::string t = ascii_vtu("8", "1", "0 1 2 3 4 5 6 7");
        t.replace(t.find("0 0 0 1 0 0 1 1 0"), 17, "0 0 0 1e308 0 0 1 1 0");
        return t;
    }());
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(far, g); }),
                          {"points_1e308.vtu\": point 1 lies at (1e+308, 0, 0) m after the transform keys"}));
    // The unit counts: an image 2 km wide in mm is 2 m wide.
    const std::string km = write_text("image_2km.vti", [] {
        std::string t = ascii_vti("0 1 0 1 0 1");
        t.replace(t.find("Spacing=\"1 1 1\""), 15, "Spacing=\"2000 1 1\"");
        return t;
    }());
    EXPECT_TRUE(has_parts(error_of([&] { gas::read_vtk_field(km, g); }), {"reach x = 2000 m"}));
    g.field_length_unit_m = 1e-3;
    EXPECT_NO_THROW(gas::read_vtk_field(km, g));
}

// What VTK quotes from a file (its name) and the names of a file's arrays reach the message escaped.
TEST(VtkField, ControlCharactersFromFilesAreShownEscaped) {
    const model::Gas g;
    const std::string odd = write_text("junk\x1b[2J.vtu", "garbage");
    const std::string vtk_says = error_of([&] { gas::read_vtk_field(odd, g); });
    EXPECT_TRUE(has_parts(vtk_says, {"junk\\x1b[2J.vtu\": cannot be read as a VTK dataset (VTK: "})) << vtk_says;
    const std::string names = write_text(
        "esc_names.vtk",
        "# vtk DataFile Version 3.0\nx\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nORIGIN 0 0 0\n"
        "SPACING 1 1 1\nPOINT_DATA 8\nSCALARS p\x1b]0;x\x07 double 1\nLOOKUP_TABLE default\n0 0 0 0 0 0 0 0\n");
    const std::string listed = error_of([&] { gas::read_vtk_field(names, g); });
    EXPECT_TRUE(has_parts(listed, {"no velocity array", "p\\x1b]0;x\\x07 (1 component, point data)"}));
    for (const std::string& m : {vtk_says, listed})
        for (const char c : m) EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20 || c == 0x7f) << m;
}

// ---- The committed OpenFOAM validation field, as the CSV and as VTK files.
namespace {

const std::string kValidationCsv =
    std::string(DEDSTREAM_SOURCE_DIR) + "/validation/openfoam/data/gas_field_0p5mm.csv.gz";

// The CSV's grid as image data (its origin and spacing as doubles: the XML writer keeps every digit).
vtkNew<vtkImageData> validation_image() {
    const gas::GridData grid = gas::read_field_csv(kValidationCsv, model::Gas{});
    vtkNew<vtkImageData> im;
    im->SetDimensions(static_cast<int>(grid.count[0]), static_cast<int>(grid.count[1]),
                      static_cast<int>(grid.count[2]));
    im->SetOrigin(grid.origin.data());
    im->SetSpacing(grid.spacing.data());
    auto a = velocity_array("U");
    for (const Vec3& u : grid.u) a->InsertNextTuple3(u.x, u.y, u.z);
    im->GetPointData()->AddArray(a);
    return im;
}

model::Case validation_case(const std::string& field) {
    model::Case c = model::default_case();
    c.powder.grains = 200;
    c.contact.enabled = false;
    c.gas.model = model::GasModel::field;
    c.gas.drag = model::DragLaw::putnam;
    c.gas.field_file = field;
    return c;
}

nlohmann::ordered_json summary_of(const RunResult& r) {
    nlohmann::ordered_json j = io::summary_json(r);
    for (const char* volatile_key : {"wall_seconds", "grain_steps_per_second", "case"}) j.erase(volatile_key);
    return j;
}

}  // namespace

TEST(VtkField, ImageDataIsTheCsvsGridToTheBit) {
    const std::string vti = write_xml_image(validation_image(), "validation.vti");
    const gas::GridFlow csv(gas::read_field_csv(kValidationCsv, model::Gas{}), false);
    const auto image = gas::read_vtk_field(vti, model::Gas{});
    for (const Vec3& p : {Vec3{0.3e-3, -2.7e-3, 4.1e-3}, Vec3{4.54e-3, 0.0, 0.1e-3}, Vec3{-6.1e-3, 5.5e-3, 11.9e-3},
                          Vec3{0.0, 0.0, 15.0e-3}}) {
        const Vec3 a = csv.velocity(p), b = image->velocity(p);
        EXPECT_EQ(a.x, b.x);
        EXPECT_EQ(a.y, b.y);
        EXPECT_EQ(a.z, b.z);
    }
    EXPECT_EQ(csv.max_speed_m_s(), image->max_speed_m_s());
}

// A whole run: on the .vti the summary is the CSV's to the bit; on a .vtu of the same nodes as hexahedra
// (trilinear too, but through the cell locator and VTK's weights) within 1e-6 relative.
TEST(VtkField, RunOnTheValidationFieldAsVtkFilesMatchesTheCsv) {
    auto im = validation_image();
    const std::string vti = write_xml_image(im, "validation_run.vti");
    vtkNew<vtkUnstructuredGrid> hex;
    {
        vtkNew<vtkPoints> pts;
        pts->SetDataTypeToDouble();
        for (vtkIdType i = 0; i < im->GetNumberOfPoints(); ++i) pts->InsertNextPoint(im->GetPoint(i));
        hex->SetPoints(pts);
        int d[3];
        im->GetDimensions(d);
        const auto id = [&](int i, int j, int k) { return vtkIdType(i + d[0] * (j + d[1] * k)); };
        for (int k = 0; k + 1 < d[2]; ++k)
            for (int j = 0; j + 1 < d[1]; ++j)
                for (int i = 0; i + 1 < d[0]; ++i) {
                    const vtkIdType c[8] = {
                        id(i, j, k),     id(i + 1, j, k),     id(i + 1, j + 1, k),     id(i, j + 1, k),
                        id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
                    hex->InsertNextCell(VTK_HEXAHEDRON, 8, c);
                }
        hex->GetPointData()->AddArray(im->GetPointData()->GetArray("U"));
    }
    const std::string vtu = write_xml_cells(hex, "validation_run.vtu");
    const nlohmann::ordered_json csv = summary_of(run_case(validation_case(kValidationCsv)));
    EXPECT_EQ(summary_of(run_case(validation_case(vti))).dump(), csv.dump());
    const nlohmann::ordered_json cells = summary_of(run_case(validation_case(vtu)));
    // Every number of the summary within 1e-5 relative or 1e-7 absolute (mm: 1e-10 m), integers equal but
    // the event count (a cost: the fast engine's bounds use max_speed_m_s, padded for cells). The paths
    // differ by the integrator's tolerance (1e-11 m and 1e-8 m/s a step: ~5e-11 m over a flight), through
    // velocities that differ by rounding and steps placed differently (the grid's node planes are kinks
    // its steps end at; the cells declare none).
    std::function<void(const nlohmann::ordered_json&, const nlohmann::ordered_json&, const std::string&)> near;
    near = [&](const nlohmann::ordered_json& a, const nlohmann::ordered_json& b, const std::string& at) {
        ASSERT_EQ(a.type(), b.type()) << at;
        if (a.is_object()) {
            for (auto it = a.begin(); it != a.end(); ++it) near(it.value(), b.at(it.key()), at + "." + it.key());
        } else if (a.is_array()) {
            ASSERT_EQ(a.size(), b.size()) << at;
            for (std::size_t i = 0; i < a.size(); ++i) near(a[i], b[i], at + "[" + std::to_string(i) + "]");
        } else if (a.is_number_float()) {
            EXPECT_NEAR(a.get<double>(), b.get<double>(), 1e-5 * std::abs(b.get<double>()) + 1e-7) << at;
        } else if (at != "summary.events") {
            EXPECT_EQ(a, b) << at;
        }
    };
    near(cells, csv, "summary");
}
