// FieldWriter: what it writes (mesh, element fields, particles) reads back exactly through the
// HDF5 C API, the XDMF sidecar points ParaView at it, and nothing half-written survives an
// aborted run.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "field_writer.hpp"
#include "paraview_support.hpp"

namespace fs = std::filesystem;
using hvi::FieldWriter;
using hvi::HistorySample;
using hvi::SnapshotView;

namespace {

// A fresh directory per test, removed after.
class FieldWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "hvi_field_writer_XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  std::vector<std::string> files_in_dir() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }
  fs::path dir_;
};

// Two quads side by side on a 3 x 2 node grid (r across, z up), counter-clockwise in (r, z).
struct TwoQuadMesh {
  std::vector<int> connectivity = {0, 1, 4, 3, 1, 2, 5, 4};
  std::vector<int> part = {1, 2};
  std::vector<double> r = {0.0, 1e-3, 2e-3, 0.0, 1e-3, 2e-3};
  std::vector<double> z = {0.0, 0.0, 0.0, 1e-3, 1e-3, 1e-3};
  std::vector<double> vr = {0.0, 1.5, 3.0, 0.0, 1.5, 3.0};
  std::vector<double> vz = {-100.0, -100.0, -100.0, -200.0, -200.0, -200.0};
  std::vector<int> alive = {1, 0};
  std::vector<double> pressure_pa = {1.25e9, -3.5e8};
  std::vector<double> plastic_strain = {0.125, 0.0};
  // Three particles, as the second quad's conversion might leave them.
  std::vector<double> particle_r = {1.5e-3, 1.25e-3, 1.75e-3};
  std::vector<double> particle_z = {0.5e-3, 0.25e-3, 0.75e-3};
  std::vector<double> particle_vr = {10.0, -2.5, 0.0};
  std::vector<double> particle_vz = {-6700.0, -6650.5, -6600.25};
  std::vector<double> particle_radius = {1.25e-4, 1.5e-4, 1e-4};
  std::vector<double> particle_mass = {1.0e-6, 2.5e-6, 3.125e-7};
  std::vector<int> particle_part = {2, 2, 1};
  std::vector<int> particle_mode = {1, 2, 1};
  std::vector<double> particle_temperature = {650.0, 804.5, 293.0};

  SnapshotView view(double time) const {
    SnapshotView v;
    v.time = time;
    v.num_nodes = 6;
    v.r = r.data();
    v.z = z.data();
    v.vr = vr.data();
    v.vz = vz.data();
    v.num_elems = 2;
    v.connectivity = connectivity.data();
    v.alive = alive.data();
    v.element_fields = {{"pressure_pa", pressure_pa.data()}, {"plastic_strain", plastic_strain.data()}};
    return v;
  }
  SnapshotView view_with_particles(double time) const {
    SnapshotView v = view(time);
    v.num_particles = 3;
    v.particle_r = particle_r.data();
    v.particle_z = particle_z.data();
    v.particle_vr = particle_vr.data();
    v.particle_vz = particle_vz.data();
    v.particle_radius = particle_radius.data();
    v.particle_mass = particle_mass.data();
    v.particle_part = particle_part.data();
    v.particle_mode = particle_mode.data();
    v.particle_temperature = particle_temperature.data();
    return v;
  }
};

std::vector<HistorySample> three_samples() {
  std::vector<HistorySample> h(3);
  for (int i = 0; i < 3; ++i) {
    h[i].time = 1e-7 * i;
    h[i].dt = 1e-9 * (i + 1);
    h[i].energy.kinetic = 1000.0 - 10.0 * i;
    h[i].energy.internal = 7.5 * i;
    h[i].energy.hourglass = 0.25 * i;
    h[i].energy.contact = 0.125 * i;
    h[i].momentum_z = -2.0 + 0.5 * i;
  }
  return h;
}

// Minimal HDF5 readers for the checks.
struct H5File {
  explicit H5File(const fs::path& path) : id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {}
  ~H5File() {
    if (id >= 0) H5Fclose(id);
  }
  hid_t id;
};

std::vector<hsize_t> dataset_shape(hid_t file, const std::string& path) {
  hid_t dset = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (dset < 0) throw std::runtime_error("no dataset " + path);
  hid_t space = H5Dget_space(dset);
  std::vector<hsize_t> dims(H5Sget_simple_extent_ndims(space));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  H5Sclose(space);
  H5Dclose(dset);
  return dims;
}

template <typename T>
std::vector<T> read_dataset(hid_t file, const std::string& path) {
  std::size_t count = 1;
  for (hsize_t d : dataset_shape(file, path)) count *= d;
  std::vector<T> values(count);
  hid_t dset = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  const hid_t mem_type = std::is_same_v<T, int> ? H5T_NATIVE_INT : H5T_NATIVE_DOUBLE;
  const herr_t status = H5Dread(dset, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Dclose(dset);
  if (status < 0) throw std::runtime_error("cannot read " + path);
  return values;
}

double read_double_attribute(hid_t file, const std::string& object, const char* name) {
  double value = 0;
  hid_t attr = H5Aopen_by_name(file, object.c_str(), name, H5P_DEFAULT, H5P_DEFAULT);
  if (attr < 0) throw std::runtime_error("no attribute " + object + "@" + name);
  H5Aread(attr, H5T_NATIVE_DOUBLE, &value);
  H5Aclose(attr);
  return value;
}

std::string read_string_attribute(hid_t file, const std::string& object, const char* name) {
  hid_t attr = H5Aopen_by_name(file, object.c_str(), name, H5P_DEFAULT, H5P_DEFAULT);
  if (attr < 0) throw std::runtime_error("no attribute " + object + "@" + name);
  hid_t type = H5Aget_type(attr);
  std::string value;
  if (H5Tis_variable_str(type) > 0) {
    char* text = nullptr;
    H5Aread(attr, type, &text);
    value = text != nullptr ? text : "";
    H5free_memory(text);
  } else {
    value.assign(H5Tget_size(type), '\0');
    H5Aread(attr, type, value.data());
    value = value.substr(0, value.find('\0'));
  }
  H5Tclose(type);
  H5Aclose(attr);
  return value;
}

bool link_exists(hid_t file, const std::string& path) { return H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0; }

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

int count_of(const std::string& text, const std::string& needle) {
  int n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// Writes the reference run and three samples: two snapshots, the first with both quads alive and
// no particles, the second with moved nodes, the second quad converted and three particles.
void write_reference_run(const fs::path& h5) {
  TwoQuadMesh mesh;
  FieldWriter writer(h5.string(), mesh.part.data(), 2);
  mesh.alive = {1, 1};
  writer.write_snapshot(mesh.view(0.0));
  mesh.alive = {1, 0};
  for (double& z : mesh.z) z -= 1e-4;
  for (double& p : mesh.pressure_pa) p *= 2;
  writer.write_snapshot(mesh.view_with_particles(2.5e-7));
  writer.write_history(three_samples());
  writer.close();
}

TEST_F(FieldWriterTest, ReadsBackExactly) {
  const fs::path h5 = dir_ / "fields.h5";
  write_reference_run(h5);
  ASSERT_TRUE(fs::exists(h5));

  H5File file(h5);
  ASSERT_GE(file.id, 0);
  const TwoQuadMesh mesh;

  EXPECT_EQ(dataset_shape(file.id, "/mesh/connectivity"), (std::vector<hsize_t>{2, 4}));
  EXPECT_EQ(read_dataset<int>(file.id, "/mesh/connectivity"), mesh.connectivity);
  EXPECT_EQ(read_dataset<int>(file.id, "/mesh/part"), mesh.part);

  EXPECT_EQ(read_double_attribute(file.id, "/snapshots/000", "time"), 0.0);
  EXPECT_EQ(read_double_attribute(file.id, "/snapshots/001", "time"), 2.5e-7);
  EXPECT_FALSE(link_exists(file.id, "/snapshots/002"));

  EXPECT_EQ(dataset_shape(file.id, "/snapshots/000/coordinates"), (std::vector<hsize_t>{6, 2}));
  const auto coords0 = read_dataset<double>(file.id, "/snapshots/000/coordinates");
  const auto coords1 = read_dataset<double>(file.id, "/snapshots/001/coordinates");
  const auto velocity = read_dataset<double>(file.id, "/snapshots/001/velocity");
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(coords0[2 * i], mesh.r[i]);
    EXPECT_EQ(coords0[2 * i + 1], mesh.z[i]);
    EXPECT_EQ(coords1[2 * i], mesh.r[i]);
    EXPECT_EQ(coords1[2 * i + 1], mesh.z[i] - 1e-4);
    EXPECT_EQ(velocity[2 * i], mesh.vr[i]);
    EXPECT_EQ(velocity[2 * i + 1], mesh.vz[i]);
  }
  EXPECT_EQ(read_dataset<int>(file.id, "/snapshots/000/alive"), (std::vector<int>{1, 1}));
  EXPECT_EQ(read_dataset<int>(file.id, "/snapshots/001/alive"), (std::vector<int>{1, 0}));
  EXPECT_EQ(read_dataset<double>(file.id, "/snapshots/000/pressure_pa"), mesh.pressure_pa);
  EXPECT_EQ(read_dataset<double>(file.id, "/snapshots/001/pressure_pa"), (std::vector<double>{2.5e9, -7e8}));
  EXPECT_EQ(read_dataset<double>(file.id, "/snapshots/001/plastic_strain"), mesh.plastic_strain);

  const auto samples = three_samples();
  const auto time = read_dataset<double>(file.id, "/history/time_s");
  const auto dt = read_dataset<double>(file.id, "/history/dt_s");
  const auto kinetic = read_dataset<double>(file.id, "/history/kinetic_j");
  const auto internal = read_dataset<double>(file.id, "/history/internal_j");
  const auto hourglass = read_dataset<double>(file.id, "/history/hourglass_j");
  const auto contact = read_dataset<double>(file.id, "/history/contact_j");
  const auto total = read_dataset<double>(file.id, "/history/total_j");
  const auto momentum = read_dataset<double>(file.id, "/history/momentum_z");
  ASSERT_EQ(time.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(time[i], samples[i].time);
    EXPECT_EQ(dt[i], samples[i].dt);
    EXPECT_EQ(kinetic[i], samples[i].energy.kinetic);
    EXPECT_EQ(internal[i], samples[i].energy.internal);
    EXPECT_EQ(hourglass[i], samples[i].energy.hourglass);
    EXPECT_EQ(contact[i], samples[i].energy.contact);
    EXPECT_EQ(total[i], samples[i].energy.total());
    EXPECT_EQ(momentum[i], samples[i].momentum_z);
  }

  EXPECT_EQ(read_string_attribute(file.id, "/snapshots/000/coordinates", "units"), "m");
  EXPECT_EQ(read_string_attribute(file.id, "/snapshots/000/velocity", "units"), "m/s");
  EXPECT_EQ(read_string_attribute(file.id, "/snapshots/000/pressure_pa", "units"), "Pa");
  EXPECT_EQ(read_string_attribute(file.id, "/history/time_s", "units"), "s");
  EXPECT_EQ(read_string_attribute(file.id, "/history/kinetic_j", "units"), "J");
}

TEST_F(FieldWriterTest, ParticlesReadBackExactly) {
  const fs::path h5 = dir_ / "fields.h5";
  write_reference_run(h5);
  H5File file(h5);
  ASSERT_GE(file.id, 0);
  const TwoQuadMesh mesh;
  const std::string at = "/snapshots/001/particles/";

  EXPECT_EQ(dataset_shape(file.id, at + "coordinates"), (std::vector<hsize_t>{3, 2}));
  EXPECT_EQ(dataset_shape(file.id, at + "velocity"), (std::vector<hsize_t>{3, 2}));
  const auto coords = read_dataset<double>(file.id, at + "coordinates");
  const auto velocity = read_dataset<double>(file.id, at + "velocity");
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(coords[2 * i], mesh.particle_r[i]);
    EXPECT_EQ(coords[2 * i + 1], mesh.particle_z[i]);
    EXPECT_EQ(velocity[2 * i], mesh.particle_vr[i]);
    EXPECT_EQ(velocity[2 * i + 1], mesh.particle_vz[i]);
  }
  EXPECT_EQ(read_dataset<double>(file.id, at + "radius"), mesh.particle_radius);
  EXPECT_EQ(read_dataset<double>(file.id, at + "mass"), mesh.particle_mass);
  EXPECT_EQ(read_dataset<int>(file.id, at + "part"), mesh.particle_part);
  EXPECT_EQ(read_dataset<int>(file.id, at + "failure_mode"), mesh.particle_mode);
  EXPECT_EQ(read_dataset<double>(file.id, at + "temperature_k"), mesh.particle_temperature);
  EXPECT_EQ(read_string_attribute(file.id, at + "coordinates", "units"), "m");
  EXPECT_EQ(read_string_attribute(file.id, at + "velocity", "units"), "m/s");
  EXPECT_EQ(read_string_attribute(file.id, at + "radius", "units"), "m");
  EXPECT_EQ(read_string_attribute(file.id, at + "mass", "units"), "kg/rad");
  EXPECT_EQ(read_string_attribute(file.id, at + "temperature_k", "units"), "K");
  EXPECT_NE(read_string_attribute(file.id, at + "failure_mode", "meaning").find("2 temperature"), std::string::npos);

  // Before anything failed: the same datasets, 0 long.
  EXPECT_EQ(dataset_shape(file.id, "/snapshots/000/particles/coordinates"), (std::vector<hsize_t>{0, 2}));
  EXPECT_EQ(dataset_shape(file.id, "/snapshots/000/particles/failure_mode"), (std::vector<hsize_t>{0}));
  EXPECT_EQ(read_dataset<int>(file.id, "/mesh/particle_vertices"), (std::vector<int>{0, 1, 2}));
}

TEST_F(FieldWriterTest, XdmfSidecarPointsAtTheFile) {
  write_reference_run(dir_ / "fields.h5");
  const fs::path xdmf = dir_ / "fields.xdmf";
  ASSERT_TRUE(fs::exists(xdmf));
  const std::string text = read_text(xdmf);

  // Per snapshot a spatial collection: the mesh, and the particles where there are any.
  EXPECT_EQ(count_of(text, "CollectionType=\"Temporal\""), 1);
  EXPECT_EQ(count_of(text, "CollectionType=\"Spatial\""), 2);
  EXPECT_EQ(count_of(text, "GridType=\"Uniform\""), 3);
  EXPECT_EQ(count_of(text, "<Grid Name=\"mesh\""), 2);
  EXPECT_EQ(count_of(text, "<Grid Name=\"particles\""), 1);
  EXPECT_EQ(count_of(text, "TopologyType=\"Quadrilateral\""), 2);
  EXPECT_EQ(count_of(text, "TopologyType=\"Polyvertex\" NumberOfElements=\"3\""), 1);
  EXPECT_EQ(count_of(text, "GeometryType=\"XY\""), 3);
  EXPECT_EQ(count_of(text, ">fields.h5:/mesh/connectivity<"), 2);
  EXPECT_EQ(count_of(text, ">fields.h5:/mesh/particle_vertices<"), 1);
  EXPECT_EQ(count_of(text, ">fields.h5:/snapshots/001/coordinates<"), 1);
  EXPECT_EQ(count_of(text, ">fields.h5:/snapshots/001/pressure_pa<"), 1);
  EXPECT_EQ(count_of(text, ">fields.h5:/snapshots/001/particles/coordinates<"), 1);
  EXPECT_EQ(count_of(text, ">fields.h5:/snapshots/001/particles/temperature_k<"), 1);
  EXPECT_EQ(count_of(text, "/snapshots/000/particles/"), 0);
  EXPECT_EQ(count_of(text, "<Time Value=\"0\"/>"), 1);
  EXPECT_EQ(count_of(text, "<Time Value=\"2.5e-07\"/>"), 1);
  EXPECT_EQ(count_of(text, "Center=\"Cell\""), 2 * 4);  // part, alive, pressure, plastic strain
  // velocity on the nodes; on the particles velocity, radius, mass, part, failure mode, T
  EXPECT_EQ(count_of(text, "Center=\"Node\""), 2 * 1 + 6);
  EXPECT_EQ(count_of(text, "<Attribute Name=\"velocity\" AttributeType=\"Vector\""), 2 + 1);
  EXPECT_EQ(text.find(dir_.string()), std::string::npos) << "paths must be relative";
  EXPECT_EQ(files_in_dir(), (std::vector<std::string>{"fields.h5", "fields.xdmf"}));

  if (!have_tool("xmllint")) GTEST_SKIP() << "xmllint not installed: XML well-formedness unchecked";
  EXPECT_EQ(std::system(("xmllint --noout " + xdmf.string()).c_str()), 0);
}

TEST_F(FieldWriterTest, RunWithoutParticlesHasNoParticleGrid) {
  TwoQuadMesh mesh;
  const fs::path h5 = dir_ / "intact.h5";
  {
    FieldWriter writer(h5.string(), mesh.part.data(), 2);
    writer.write_snapshot(mesh.view(0.0));
    writer.write_snapshot(mesh.view(1e-7));
    writer.write_history(three_samples());
    writer.close();
  }
  H5File file(h5);
  EXPECT_EQ(dataset_shape(file.id, "/snapshots/001/particles/coordinates"), (std::vector<hsize_t>{0, 2}));
  EXPECT_EQ(dataset_shape(file.id, "/mesh/particle_vertices"), (std::vector<hsize_t>{0}));
  const fs::path xdmf = dir_ / "intact.xdmf";
  const std::string text = read_text(xdmf);
  EXPECT_EQ(count_of(text, "CollectionType=\"Spatial\""), 2);
  EXPECT_EQ(count_of(text, "GridType=\"Uniform\""), 2);
  EXPECT_EQ(text.find("Polyvertex"), std::string::npos);
  EXPECT_EQ(text.find("particle"), std::string::npos);
  if (!have_tool("xmllint")) GTEST_SKIP() << "xmllint not installed: XML well-formedness unchecked";
  EXPECT_EQ(std::system(("xmllint --noout " + xdmf.string()).c_str()), 0);
}

// ParaView's own readers, where it is installed: all three open every snapshot with the right
// blocks, arrays and values (velocities as 2- or 3-component vectors).
TEST_F(FieldWriterTest, ParaViewReadsMeshAndParticles) {
  if (!have_tool("pvpython")) GTEST_SKIP() << "pvpython (ParaView) not installed";
  write_reference_run(dir_ / "fields.h5");
  const fs::path script = dir_ / "check.py";
  std::ofstream(script) << pvpython_prelude << R"(path = sys.argv[1]
for make in (pv.Xdmf3ReaderS, pv.Xdmf3ReaderT, pv.XDMFReader):
    name = make.__name__
    reader = make(FileNames=[path]) if make is pv.XDMFReader else make(FileName=[path])
    times = list(reader.TimestepValues)
    assert times == [0.0, 2.5e-07], (name, times)
    shapes = []
    for t in times:
        reader.UpdatePipeline(t)
        shapes.append(sorted((b.GetNumberOfPoints(), b.GetNumberOfCells()) for b in leaves(sm.Fetch(reader))))
    assert shapes == [[(6, 2)], [(3, 3), (6, 2)]], (name, shapes)
    particles = [b for b in leaves(sm.Fetch(reader)) if b.GetNumberOfPoints() == 3][0]
    mesh = [b for b in leaves(sm.Fetch(reader)) if b.GetNumberOfPoints() == 6][0]
    pd = particles.GetPointData()
    v = pd.GetArray('velocity')
    assert v is not None and v.GetTuple(1)[:2] == (-2.5, -6650.5), (name, v and v.GetTuple(1))
    assert pd.GetArray('temperature_k').GetTuple1(1) == 804.5, name
    assert pd.GetArray('failure_mode').GetTuple1(1) == 2, name
    assert particles.GetPoint(2)[:2] == (1.75e-3, 0.75e-3), (name, particles.GetPoint(2))
    assert mesh.GetPointData().GetArray('velocity').GetTuple(5)[:2] == (3.0, -200.0), name
    assert mesh.GetCellData().GetArray('alive').GetTuple1(1) == 0, name
print('ok')
)";
  const std::string command = "pvpython --force-offscreen-rendering " + script.string() + " " +
                              (dir_ / "fields.xdmf").string() + " > " + (dir_ / "pv.txt").string() + " 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << read_text(dir_ / "pv.txt");
}

TEST_F(FieldWriterTest, H5dumpReadsTheFile) {
  write_reference_run(dir_ / "fields.h5");
  if (!have_tool("h5dump")) GTEST_SKIP() << "h5dump not installed";
  const fs::path dump = dir_ / "dump.txt";
  const std::string command = "h5dump -d /history/total_j " + (dir_ / "fields.h5").string() + " > " + dump.string();
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_NE(read_text(dump).find("1000, 997.875, 995.75"), std::string::npos) << read_text(dump);
}

TEST_F(FieldWriterTest, DestroyedWithoutCloseLeavesNothing) {
  TwoQuadMesh mesh;
  {
    FieldWriter writer((dir_ / "aborted.h5").string(), mesh.part.data(), 2);
    writer.write_snapshot(mesh.view(0.0));
    writer.write_history(three_samples());
    EXPECT_EQ(files_in_dir(), (std::vector<std::string>{"aborted.h5.tmp"}));
  }
  EXPECT_TRUE(files_in_dir().empty());
}

TEST_F(FieldWriterTest, KeepsThePreviousFileUntilClose) {
  const fs::path h5 = dir_ / "fields.h5";
  write_reference_run(h5);
  const auto before = fs::file_size(h5);
  TwoQuadMesh mesh;
  {
    FieldWriter writer(h5.string(), mesh.part.data(), 2);
    writer.write_snapshot(mesh.view(0.0));
  }
  EXPECT_EQ(fs::file_size(h5), before);
  EXPECT_EQ(files_in_dir(), (std::vector<std::string>{"fields.h5", "fields.xdmf"}));
}

TEST_F(FieldWriterTest, OptionalPartsMayBeLeftOut) {
  TwoQuadMesh mesh;
  SnapshotView view = mesh.view(0.0);
  view.alive = nullptr;
  view.element_fields.clear();
  const fs::path h5 = dir_ / "bare.h5";
  {
    FieldWriter writer(h5.string(), mesh.part.data(), 2);
    writer.write_snapshot(view);
    writer.write_history({});
    writer.close();
    writer.close();  // a second close does nothing
  }
  H5File file(h5);
  EXPECT_TRUE(link_exists(file.id, "/snapshots/000/coordinates"));
  EXPECT_FALSE(link_exists(file.id, "/snapshots/000/alive"));
  EXPECT_EQ(dataset_shape(file.id, "/history/time_s"), (std::vector<hsize_t>{0}));
  EXPECT_EQ(read_text(dir_ / "bare.xdmf").find("alive"), std::string::npos);
}

TEST_F(FieldWriterTest, ErrorsNameThePath) {
  TwoQuadMesh mesh;
  const fs::path missing = dir_ / "no_such_dir" / "fields.h5";
  try {
    FieldWriter writer(missing.string(), mesh.part.data(), 2);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }

  const fs::path h5 = dir_ / "bad.h5";
  {
    FieldWriter writer(h5.string(), mesh.part.data(), 2);
    SnapshotView view = mesh.view(0.0);
    view.element_fields.push_back({"has/slash", mesh.pressure_pa.data()});
    EXPECT_THROW(writer.write_snapshot(view), std::runtime_error);
    view = mesh.view(0.0);
    view.element_fields.push_back({"pressure_pa", mesh.pressure_pa.data()});  // duplicate
    try {
      writer.write_snapshot(view);
      FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(h5.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("pressure_pa given twice"), std::string::npos) << e.what();
    }
    view = mesh.view(1e-7);
    view.num_elems = 1;
    EXPECT_THROW(writer.write_snapshot(view), std::runtime_error);
    view = mesh.view(1e-7);
    view.element_fields.push_back({"particles", mesh.pressure_pa.data()});  // the group's name
    EXPECT_THROW(writer.write_snapshot(view), std::runtime_error);
    view = mesh.view_with_particles(1e-7);
    view.particle_mode = nullptr;
    try {
      writer.write_snapshot(view);
      FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("3 particles but no particle_mode"), std::string::npos) << e.what();
    }
    view.num_particles = -1;
    EXPECT_THROW(writer.write_snapshot(view), std::runtime_error);
    writer.write_snapshot(mesh.view(2e-7));  // the rejected snapshots left nothing behind
    writer.write_history(three_samples());
    EXPECT_THROW(writer.write_history(three_samples()), std::runtime_error);
  }
  EXPECT_TRUE(files_in_dir().empty());
}

}  // namespace
