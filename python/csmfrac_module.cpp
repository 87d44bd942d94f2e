// The Python module `csmfrac` (pybind11): scenes, worlds built from a
// scene or from numpy arrays, stepping, the state as numpy views (no
// copies), the surface with stable piece ids, fracture events, pieces,
// grabs, live settings, and the run and file writers. Errors are
// csmfrac.Error with the library's one-line message. docs/python.md.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "csmfrac/error.hpp"
#include "csmfrac/export.hpp"
#include "csmfrac/mesh_io.hpp"
#include "csmfrac/run.hpp"
#include "csmfrac/scene.hpp"
#include "csmfrac/world.hpp"

namespace py = pybind11;
using namespace csmfrac;

namespace {

// Views that never dangle. Each view's numpy base is a ViewBase, which
// keeps its world alive and counts itself in the generation of views it was
// made in. Before each step (which may move the arrays: a cut appends, a
// compaction renumbers), and after each fracture listener call (a listener
// may take views in the middle of step_frame's substeps), if a view of the
// current generation is alive, the world hands that generation the storage
// its views read (World::detachArrays) and goes on with copies: the views
// keep showing the state they showed, and a new generation starts. Without
// live views nothing is copied.
struct ViewGeneration {
  World::ArrayStorage storage;  // filled when the world moved on
  int live = 0;                 // ViewBases of this generation alive
};

// The World Python sees: the library's, with the state of its views and the
// UVs of the surface it was made from kept in C++, out of Python's reach.
struct PyWorld : World {
  explicit PyWorld(World&& world) : World(std::move(world)) {}
  std::shared_ptr<ViewGeneration> views = std::make_shared<ViewGeneration>();
  std::optional<TexcoordSource> texcoords;  // World.from_scene: its input surface's UVs
};

struct ViewBase {
  ViewBase(std::shared_ptr<ViewGeneration> g, py::object w) : generation(std::move(g)), world(std::move(w)) {
    ++generation->live;
  }
  ~ViewBase() { --generation->live; }
  ViewBase(const ViewBase&) = delete;
  ViewBase& operator=(const ViewBase&) = delete;
  std::shared_ptr<ViewGeneration> generation;
  py::object world;
};

// With the GIL. The next generation is made first, so that nothing after
// the detach can fail.
void retireViews(PyWorld& world) {
  if (world.views->live == 0) return;
  auto next = std::make_shared<ViewGeneration>();
  world.detachArrays(world.views->storage);
  world.views = std::move(next);
}

// World::step or World::stepFrame, the views retired first (with the GIL),
// then without the GIL.
template <void (World::*Step)()>
void stepWorld(PyWorld& world) {
  retireViews(world);
  py::gil_scoped_release release;
  (world.*Step)();
}

py::object viewBase(const py::object& self) {
  return py::cast(std::make_unique<ViewBase>(self.cast<PyWorld&>().views, self));
}

// A read-only (n, 3) float32 view of `data`, based on `owner`.
py::array vec3View(std::span<const Vec3f> data, py::handle owner) {
  static_assert(sizeof(Vec3f) == 3 * sizeof(float));
  py::array view(py::dtype::of<float>(), {py::ssize_t(data.size()), py::ssize_t(3)},
                 {py::ssize_t(sizeof(Vec3f)), py::ssize_t(sizeof(float))}, reinterpret_cast<const float*>(data.data()),
                 owner);
  view.attr("flags").attr("writeable") = false;
  return view;
}

template <typename T>
py::array scalarView(std::span<const T> data, py::handle owner) {
  py::array view(py::dtype::of<T>(), {py::ssize_t(data.size())}, {py::ssize_t(sizeof(T))}, data.data(), owner);
  view.attr("flags").attr("writeable") = false;
  return view;
}

// Events and pieces as the library writes them into summary.json (the
// same keys), through Python's json module.
py::object fromJson(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

py::object eventsList(std::span<const FractureEvent> events, int substeps) {
  return fromJson(fractureEventsJsonText(events, substeps));
}

// The settings enums by the names scene files use ("gauss_seidel", "multi").
template <typename E>
E enumNamed(const std::string& name, std::initializer_list<E> values, const char* what) {
  std::string known;
  for (E e : values) {
    if (name == toString(e)) return e;
    known += std::string(known.empty() ? "" : ", ") + toString(e);
  }
  throw Error(ErrorKind::Usage, std::string(what) + ": \"" + name + "\" is not one of " + known);
}

Vec3f toVec3f(const std::array<double, 3>& a) { return {float(a[0]), float(a[1]), float(a[2])}; }

// The world settings a scene's JSON keys give ("material", "solver",
// "fracture", "handles", "initial", "colliders", "contact"), read and
// checked by the scene reader itself.
WorldSettings settingsFromDict(const py::object& settings) {
  if (settings.is_none()) return WorldSettings{};
  if (!py::isinstance<py::dict>(settings)) throw Error(ErrorKind::Usage, "World.from_arrays: settings must be a dict");
  py::dict keys = py::dict(settings);
  for (const auto& [key, value] : keys) {
    const std::string k = py::str(key);
    if (k != "material" && k != "solver" && k != "fracture" && k != "handles" && k != "initial" && k != "colliders" &&
        k != "contact")
      throw Error(ErrorKind::Usage, "World.from_arrays: settings key \"" + k +
                                        "\" is not one of material, solver, fracture, handles, initial, colliders, "
                                        "contact");
  }
  keys = keys.attr("copy")();  // the caller's dict stays as it was
  keys["mesh"] = py::dict(py::arg("generator") = "single_tet");
  const std::string text = py::str(py::module_::import("json").attr("dumps")(keys));
  return parseScene(text, "settings", ".").world;
}

World worldFromArrays(const py::array_t<double, py::array::c_style | py::array::forcecast>& vertices,
                      const py::array& tetArray, const py::object& settings, const py::object& density) {
  if (vertices.ndim() != 2 || vertices.shape(1) != 3 || vertices.shape(0) == 0)
    throw Error(ErrorKind::Usage, "World.from_arrays: vertices must have shape (n, 3) with n > 0");
  const char kind = tetArray.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw Error(ErrorKind::Usage, "World.from_arrays: tets must be integers (vertex numbers), not dtype " +
                                      std::string(py::str(tetArray.dtype())));
  const auto tets = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(tetArray);
  if (tets.ndim() != 2 || tets.shape(1) != 4 || tets.shape(0) == 0)
    throw Error(ErrorKind::Usage, "World.from_arrays: tets must have shape (m, 4) with m > 0");
  RawTetMesh raw;
  raw.source = "arrays";
  const auto v = vertices.unchecked<2>();
  for (py::ssize_t i = 0; i < v.shape(0); ++i) raw.points.push_back({v(i, 0), v(i, 1), v(i, 2)});
  const auto t = tets.unchecked<2>();
  for (py::ssize_t i = 0; i < t.shape(0); ++i) {
    Tet tet{};
    for (int k = 0; k < 4; ++k) {
      const int64_t id = t(i, k);
      if (id < 0 || id >= int64_t(raw.points.size()))
        throw Error(ErrorKind::Mesh, "arrays: tet " + std::to_string(i) + " names vertex " + std::to_string(id) +
                                         ", not in 0.." + std::to_string(raw.points.size() - 1));
      tet[std::size_t(k)] = uint32_t(id);
    }
    raw.tets.push_back(tet);
  }
  WorldSettings s = settingsFromDict(settings);
  if (!density.is_none()) {
    if (!settings.is_none() && py::dict(settings).contains("material") &&
        py::dict(py::dict(settings)["material"]).contains("density"))
      throw Error(ErrorKind::Usage, "World.from_arrays: density given twice (the argument and material.density)");
    s.material.density = density.cast<double>();
    if (!(s.material.density > 0.0) || !std::isfinite(s.material.density))
      throw Error(ErrorKind::Usage, "World.from_arrays: density must be a positive number");
  }
  return World(buildTetMesh(raw, s.material.density), s);
}

// The UVs of the world's surface, 3 per triangle: from the scene's input
// surface for a world made by World.from_scene, box-mapped otherwise.
std::vector<TexCoord> texcoordsOf(const PyWorld& world) {
  std::vector<TexCoord> uv;
  if (world.texcoords)
    world.texcoords->assign(world.surface(), world.restPositions(), uv);
  else
    TexcoordSource(world.restPositions()).assign(world.surface(), world.restPositions(), uv);
  return uv;
}

py::dict surfaceDict(const PyWorld& world) {
  const BoundarySurface& s = world.surface();
  py::array_t<uint32_t> triangles({py::ssize_t(s.triangles.size()), py::ssize_t(3)});
  py::array_t<uint32_t> pieces(py::ssize_t(s.piece.size()));
  py::array_t<bool> crack(py::ssize_t(s.tags.size()));
  auto tri = triangles.mutable_unchecked<2>();
  auto piece = pieces.mutable_unchecked<1>();
  auto isCrack = crack.mutable_unchecked<1>();
  for (std::size_t i = 0; i < s.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) tri(py::ssize_t(i), k) = s.triangles[i][std::size_t(k)];
    piece(py::ssize_t(i)) = s.piece[i];
    isCrack(py::ssize_t(i)) = s.tags[i] == FaceTag::Crack;
  }
  const std::vector<TexCoord> uv = texcoordsOf(world);
  py::array_t<float> uvs({py::ssize_t(s.triangles.size()), py::ssize_t(3), py::ssize_t(2)});
  if (!uv.empty()) std::memcpy(uvs.mutable_data(), uv.data(), uv.size() * sizeof(TexCoord));
  py::dict d;
  d["triangles"] = triangles;
  d["piece"] = pieces;
  d["crack"] = crack;
  d["uv"] = uvs;
  return d;
}

// The valid clusters as arrays: the centre vertex, the current centroid and
// the largest principal stretch on the last sweep's result, the cooldown,
// and the members as one array with offsets.
py::dict clustersDict(const PyWorld& world) {
  const ClusterView view = world.clusters();
  std::vector<uint32_t> ids;
  for (uint32_t c = 0; c < view.size(); ++c)
    if (view.valid(c)) ids.push_back(c);
  const auto k = py::ssize_t(ids.size());
  py::array_t<uint32_t> center(k);
  py::array_t<float> centroid({k, py::ssize_t(3)});
  py::array_t<float> lambda(k);
  py::array_t<int32_t> cooldown(k);
  py::array_t<uint32_t> offsets(k + 1);
  std::vector<uint32_t> members;
  auto of = offsets.mutable_unchecked<1>();
  of(0) = 0;
  auto ce = center.mutable_unchecked<1>();
  auto cm = centroid.mutable_unchecked<2>();
  auto la = lambda.mutable_unchecked<1>();
  auto co = cooldown.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < k; ++i) {
    const uint32_t c = ids[std::size_t(i)];
    ce(i) = view.centerVertex(c);
    const Vec3f x = view.centroid(c);
    cm(i, 0) = x.x;
    cm(i, 1) = x.y;
    cm(i, 2) = x.z;
    la(i) = view.lambdaMax(c);
    co(i) = view.cooldown(c);
    const std::span<const uint32_t> m = view.members(c);
    members.insert(members.end(), m.begin(), m.end());
    of(i + 1) = uint32_t(members.size());
  }
  py::dict d;
  d["center"] = center;
  d["centroid"] = centroid;
  d["lambda_max"] = lambda;
  d["cooldown"] = cooldown;
  d["offsets"] = offsets;
  d["members"] = py::array_t<uint32_t>(py::ssize_t(members.size()), members.data());
  return d;
}

}  // namespace

PYBIND11_MODULE(csmfrac, m) {
  m.doc() = "csmfrac: real-time fracture of elastic solids with Clustered Shape Matching (docs/python.md)";
  py::register_exception<Error>(m, "Error");

  py::class_<Scene>(m, "Scene")
      .def_readonly("name", &Scene::name)
      .def_readonly("description", &Scene::description)
      .def_readonly("frames", &Scene::frames)
      .def_readonly("path", &Scene::path)
      .def_property_readonly("output_dir", [](const Scene& s) { return s.output.dir; })
      .def_property_readonly("dt", [](const Scene& s) { return s.world.solver.dtSeconds; })
      .def_property_readonly("substeps", [](const Scene& s) { return s.world.solver.substeps; });
  m.def("load_scene", &loadScene, py::arg("path"), py::arg("overrides") = std::vector<std::string>{},
        "Reads and checks a scene file; overrides are \"key.path=value\" as for --set.");

  py::class_<LiveSettings>(m, "LiveSettings")
      .def(py::init<>())
      .def_readwrite("alpha", &LiveSettings::alpha)
      .def_readwrite("iterations", &LiveSettings::iterations)
      .def_readwrite("threads", &LiveSettings::threads)
      .def_readwrite("fracture", &LiveSettings::fracture)
      .def_readwrite("threshold", &LiveSettings::threshold)
      .def_property(
          "sweep", [](const LiveSettings& l) { return std::string(toString(l.sweep)); },
          [](LiveSettings& l, const std::string& name) {
            l.sweep = enumNamed(name, {SweepType::GaussSeidel, SweepType::Jacobi, SweepType::ColoredGaussSeidel}, "sweep");
          })
      .def_property(
          "mode", [](const LiveSettings& l) { return std::string(toString(l.mode)); },
          [](LiveSettings& l, const std::string& name) {
            l.mode = enumNamed(name, {FractureMode::Thesis, FractureMode::Multi}, "mode");
          });

  py::class_<ViewBase>(m, "_ViewBase");  // a view's numpy base: keeps its world and storage alive
  py::class_<World>(m, "_World");        // the library's World; Python's World below is a PyWorld
  py::class_<PyWorld, World>(m, "World")
      .def_static(
          "from_scene",
          [](const Scene& scene) {
            TriangleSurface input;
            PyWorld world(makeSceneWorld(scene, nullptr, &input));
            world.texcoords.emplace(world.restPositions(), input);
            // What `csmfrac run` warns of before the first step, as Python warnings.
            for (const std::string& warning : firstStepWarnings(scene, world))
              py::module_::import("warnings").attr("warn")(scene.path + ": " + warning);
            return world;
          },
          py::arg("scene"),
          "The world a scene describes (its mesh loaded and built). A step too long for its fastest impact "
          "(docs/contact.md, 'Fast impacts') is a UserWarning.")
      .def_static(
          "from_arrays",
          [](const py::array_t<double, py::array::c_style | py::array::forcecast>& vertices,
             const py::array& tets, const py::object& settings, const py::object& density) {
            return PyWorld(worldFromArrays(vertices, tets, settings, density));
          },
          py::arg("vertices"), py::arg("tets"),
                  py::arg("settings") = py::none(), py::arg("density") = py::none(),
                  "A world from an (n, 3) vertex array and an (m, 4) integer tet array; settings holds a scene's "
                  "\"material\", \"solver\", \"fracture\", \"handles\", \"initial\", \"colliders\" and \"contact\" keys "
                  "(docs/scenes.md); density "
                  "(kg/m^3) is material.density's default of 1000 unless given here or there.")
      .def("step", &stepWorld<&World::step>, "One time step.")
      .def("step_frame", &stepWorld<&World::stepFrame>,
           "One output frame: solver.substeps steps.")
      .def_property_readonly("time", &World::time)
      .def_property_readonly(
          "last_frame_ms",
          [](const World& w) {
            double ms = 0.0;
            for (double stage : w.lastFrameProfile().stageMs) ms += stage;
            return ms;
          },
          "Milliseconds the last step_frame spent in its stages, measured inside the library")
      .def_property_readonly("step_count", &World::stepCount)
      .def_property_readonly(
          "positions", [](py::object self) { return vec3View(self.cast<const World&>().positions(), viewBase(self)); },
          "(n, 3) float32, read-only, no copy; a view kept past a step shows the state it showed (docs/python.md)")
      .def_property_readonly(
          "velocities", [](py::object self) { return vec3View(self.cast<const World&>().velocities(), viewBase(self)); })
      .def_property_readonly(
          "rest_positions",
          [](py::object self) { return vec3View(self.cast<const World&>().restPositions(), viewBase(self)); })
      .def_property_readonly(
          "vertex_valid",
          [](py::object self) { return scalarView<uint8_t>(self.cast<const World&>().mesh().vertexValid, viewBase(self)); })
      .def_property_readonly(
          "vertex_pieces",
          [](py::object self) { return scalarView<uint32_t>(self.cast<const World&>().vertexPieces(), viewBase(self)); })
      .def_property_readonly(
          "piece_ids",
          [](py::object self) { return scalarView<uint32_t>(self.cast<const World&>().pieceIds(), viewBase(self)); })
      .def_property_readonly("piece_count", &World::pieceCount)
      .def("surface", &surfaceDict, "The boundary: triangles (k, 3), piece (stable ids) and crack (bool) per triangle, uv (k, 3, 2) per corner.")
      .def("clusters", &clustersDict,
           "The valid clusters: center (k,) vertex ids, centroid (k, 3) and lambda_max (k,) on the last sweep's result, cooldown (k,) steps, and their members: members[offsets[i]:offsets[i+1]] (vertex ids, ascending).")
      .def("pieces", [](const World& w) {
        const std::vector<PieceInfo> pieces = w.pieces();
        py::list out = fromJson(piecesJsonText(pieces));
        for (std::size_t i = 0; i < pieces.size(); ++i) out[i]["number"] = pieces[i].piece;
        return out;
      })
      .def("piece_history", [](const World& w) {
        py::list out;
        for (const PieceRecord& r : w.pieceHistory()) {
          py::dict d;
          d["id"] = r.id;
          d["parent"] = r.parent == kInvalidIndex ? py::object(py::none()) : py::object(py::int_(r.parent));
          d["born_step"] = r.bornStep;
          d["broken_step"] = r.brokenStep;
          out.append(d);
        }
        return out;
      })
      .def(
          "piece_number",
          [](const World& w, uint32_t id) -> py::object {
            const uint32_t number = w.pieceNumber(id);
            return number == kInvalidIndex ? py::object(py::none()) : py::object(py::int_(number));
          },
          py::arg("id"), "The number piece `id` has now, or None when it has broken or never was.")
      .def(
          "fracture_events",
          [](const World& w, std::size_t since) {
            const std::vector<FractureEvent>& log = w.fractureLog();
            return eventsList(std::span(log).subspan(std::min(since, log.size())), w.settings().solver.substeps);
          },
          py::arg("since") = 0, "Fracture events from number `since` on (a queue: keep how many you read).")
      .def(
          "set_fracture_listener",
          [](PyWorld& w, py::object listener) {
            if (listener.is_none()) return w.setFractureListener({});
            if (!PyCallable_Check(listener.ptr())) throw Error(ErrorKind::Usage, "set_fracture_listener: not callable");
            // step() runs without the GIL and copies the listener: the
            // Python object is held by a shared pointer, whose copies touch
            // no Python refcount, and it is released with the GIL held.
            std::shared_ptr<py::object> held(new py::object(listener), [](py::object* o) {
              py::gil_scoped_acquire gil;
              delete o;
            });
            const int substeps = w.settings().solver.substeps;  // fixed for the world's life
            // The listener belongs to the world, so `world` outlives it.
            PyWorld* world = &w;
            w.setFractureListener([held, substeps, world](const FractureEvent& e) {
              py::gil_scoped_acquire gil;
              (*held)(eventsList(std::span(&e, 1), substeps)[py::int_(0)]);
              retireViews(*world);  // views it took: the step may go on (substeps)
            });
          },
          py::arg("listener"), "Called with each event (a dict) at the end of its step; None removes it.")
      .def(
          "grab",
          [](World& w, const std::vector<uint32_t>& vertices, const std::vector<std::array<double, 3>>& targets) {
            std::vector<Vec3f> t;
            for (const auto& a : targets) t.push_back(toVec3f(a));
            w.grab(vertices, t);
          },
          py::arg("vertices"), py::arg("targets"))
      .def("release_grab", &World::releaseGrab)
      .def(
          "set_vertex_velocity",
          [](World& w, uint32_t v, const std::array<double, 3>& vel) { w.setVertexVelocity(v, toVec3f(vel)); },
          py::arg("vertex"), py::arg("velocity"))
      .def(
          "add_piece_impulse",
          [](World& w, uint32_t piece, const std::array<double, 3>& j, const std::array<double, 3>& at) {
            w.addPieceImpulse(piece, {j[0], j[1], j[2]}, {at[0], at[1], at[2]});
          },
          py::arg("piece"), py::arg("impulse"), py::arg("point"))
      .def("live_settings", &World::liveSettings)
      .def("set_live_settings", &World::setLiveSettings, py::arg("settings"))
      .def("state_hash", [](const World& w) { return stateHashText(w.stateHash()); })
      .def(
          "backend_report",
          [](const World& w) {
            const BackendReport r = w.backendReport();
            py::dict d;
            d["backend"] = r.backend;
            d["device"] = r.device;
            d["fallback"] = r.fallback;
            d["steps"] = r.steps;
            d["upload_bytes"] = r.uploadBytes;
            d["download_bytes"] = r.downloadBytes;
            d["cluster_bytes"] = r.clusterBytes;
            d["cluster_uploads"] = r.clusterUploads;
            d["integrated_steps"] = r.integratedSteps;
            d["analysis_steps"] = r.analysisSteps;
            d["analysis_submits"] = r.analysisSubmits;
            d["analysis_rows"] = r.analysisRows;
            d["full_cluster_bytes"] = r.fullClusterBytes;
            d["dispatches"] = r.dispatches;
            d["submits"] = r.submits;
            d["growths"] = r.growths;
            return d;
          },
          "Where the sweeps run (solver.backend) and what crossed to and from the GPU: a dict (docs/gpu.md).")
      .def(
          "write_obj",
          [](const PyWorld& w, const std::string& path, bool uv) {
            const std::vector<TexCoord> uvs = uv ? texcoordsOf(w) : std::vector<TexCoord>{};
            writeFileAtomic(path, surfaceObjText(w.surface(), w.positions(), "", "csmfrac (Python)", true, uvs));
          },
          py::arg("path"), py::arg("uv") = true)
      .def(
          "write_glb",
          [](const PyWorld& w, const std::string& path, bool uv) {
            const std::vector<TexCoord> uvs = uv ? texcoordsOf(w) : std::vector<TexCoord>{};
            writeFileAtomic(path, surfaceGlb(w.surface(), w.positions(), "csmfrac (Python)", uvs));
          },
          py::arg("path"), py::arg("uv") = true)
      .def(
          "write_vtu",
          [](const World& w, const std::string& path) {
            writeFileAtomic(path, tetsVtuText(w.mesh(), w.positions(), w.velocities(), w.tetPieceIds(), VtuEncoding::Binary));
          },
          py::arg("path"));

  m.def(
      "run_scene",
      [](const Scene& scene, const std::string& out) {
        RunOptions options;
        options.outDir = out;
        RunSummary s;
        {
          py::gil_scoped_release release;
          s = runScene(scene, options);
        }
        return py::module_::import("json").attr("loads")(summaryJsonText(s));
      },
      py::arg("scene"), py::arg("out") = "", "Runs a scene as `csmfrac run` does; returns summary.json as a dict.");
  m.def("glb_problem", [](const py::bytes& b) { return glbProblem(std::string(b)); }, py::arg("data"),
        "The first way GLB bytes break the glTF 2.0 specification, or \"\".");
}
