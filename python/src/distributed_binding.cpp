// volcast.MpiSession, volcast.distribute and volcast.DistributedRenderer: data-parallel rendering
// under mpirun (docs/distributed.md), one brick of the volume per rank, composited by IceT onto
// rank 0. Every call is collective, as in volcast/distributed.h; each releases the GIL while it
// waits for the other ranks.
#include <pybind11/stl.h>

#include <functional>
#include <memory>
#include <mutex>

#include "bindings.h"
#include "py_distributed.h"
#include "py_image.h"
#include "py_volume.h"
#include "render_request.h"
#include "volcast/error.h"

namespace volcast::python {

namespace {

using Vec3 = std::array<float, 3>;

// MPI may be initialised once per process: one session, made on first use and released at
// interpreter exit (atexit, below); objects still holding it finalise MPI when they go.
std::shared_ptr<MpiSession>& sessionSlot() {
  static std::shared_ptr<MpiSession> session;
  return session;
}
bool& sessionReleased() {
  static bool released = false;
  return released;
}

std::shared_ptr<MpiSession> processSession() {
  if (sessionReleased()) {
    throw Error(ErrorKind::Runtime, "MpiSession: MPI was finalised at exit; it cannot restart");
  }
  auto& s = sessionSlot();
  if (!s) {
    py::gil_scoped_release nogil;
    s = std::make_shared<MpiSession>();
  }
  return s;
}

// MpiSession(comm): the world's session, or one on a communicator of mpi4py's (a group of the
// ranks), by its Fortran handle.
std::shared_ptr<MpiSession> sessionOn(const py::object& comm) {
  if (comm.is_none()) return processSession();
  if (!py::hasattr(comm, "py2f")) {
    throw Error(ErrorKind::Usage,
                "MpiSession: comm: expected an mpi4py communicator (with py2f()), found " +
                    py::str(py::type::of(comm).attr("__name__")).cast<std::string>());
  }
  const MpiCommunicator handle{comm.attr("py2f")().cast<int>()};
  py::gil_scoped_release nogil;
  return std::make_shared<MpiSession>(handle);
}

// Readers that fail inside the collective reading, so that a rank's bad argument ends the call
// on every rank (an exception before it would leave the others waiting).
PartReaders failingReaders(ErrorKind kind, std::string message) {
  PartReaders r;
  r.loadWhole = [kind, message]() -> Volume { throw Error(kind, message); };
  r.mapWhole = r.loadWhole;
  return r;
}

// A Volume every rank holds (each copies its part out) or only rank 0 (it sends the parts).
PartReaders volumeReaders(const py::object& source, bool rootOnly, int rank) {
  if (source.is_none()) {
    if (rootOnly && rank != 0) return PartReaders{};  // only rank 0's readers are called
    return failingReaders(ErrorKind::Usage,
                          "distribute: source: expected a path or a Volume, found None (None "
                          "only on ranks other than 0, with root_only=True)");
  }
  const auto* pv = py::isinstance<PyVolume>(source) ? &source.cast<const PyVolume&>() : nullptr;
  if (!pv) {
    return failingReaders(ErrorKind::Usage,
                          "distribute: source: expected a path or a Volume, found " +
                              py::str(py::type::of(source).attr("__name__")).cast<std::string>());
  }
  if (pv->volume->memory() != VoxelMemory::Host) {
    return failingReaders(ErrorKind::BadInput,
                          "distribute: source: expected a Volume in host memory, found a CUDA "
                          "device array (copy it to the host first)");
  }
  PartReaders r;
  const std::function<Volume()> view = [v = pv->volume] { return *v; };  // no voxels copied
  r.loadWhole = view;
  if (!rootOnly) r.mapWhole = view;
  r.mapWholeIs = "the Volume every rank holds";
  return r;
}

PyDistributedVolume distribute(const std::shared_ptr<MpiSession>& session, const py::object& source,
                               const std::optional<std::string>& format,
                               const std::optional<std::array<int64_t, 3>>& dims,
                               const py::object& dtype, const std::optional<Vec3>& spacing,
                               const std::string& endian, uint64_t headerBytes,
                               std::optional<int> ghost, bool rootOnly) {
  RenderOptions isoAtOneVoxel;  // the default ghost layers: every mode at steps up to 1 voxel
  isoAtOneVoxel.mode = RenderMode::Iso;
  isoAtOneVoxel.stepVoxels = 1.0f;
  const int layers = ghost.value_or(ghostLayersFor(isoAtOneVoxel));
  if (layers < 0 || layers > 64) {
    throwBadInput("distribute", "ghost", "0..64 voxels", std::to_string(layers));
  }
  PartReaders readers;
  if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
    const auto path = py::module_::import("os").attr("fspath")(source).cast<std::string>();
    readers = fileReaders(path, loadOptionsOf(format, dims, dtype, spacing, endian, headerBytes));
  } else {
    readers = volumeReaders(source, rootOnly, session->rank());
  }
  if (rootOnly) readers.mapWhole = nullptr;
  PyDistributedVolume out;
  out.session = session;
  {
    py::gil_scoped_release nogil;
    auto v = std::make_shared<DistributedVolume>(distributeVolume(*session, readers, layers));
    out.geometry = v->wholeGeometry();
    out.volume = std::move(v);
  }
  return out;
}

py::dict distributedStatsDict(const DistributedStats& s) {
  using namespace py::literals;
  return py::dict("ranks"_a = s.ranks, "total_ms"_a = s.totalMs, "render_ms_max"_a = s.renderMsMax,
                  "render_ms_min"_a = s.renderMsMin, "composite_wall_ms"_a = s.compositeWallMs,
                  "icet_ms"_a = s.icetMs, "icet_composite_ms"_a = s.icetCompositeMs,
                  "finish_ms"_a = s.finishMs, "bytes_sent_max"_a = s.bytesSentMax,
                  "bytes_sent_total"_a = s.bytesSentTotal, "strategy"_a = s.strategy,
                  "local"_a = statsDict(s.local));
}

class PyDistributedRenderer {
 public:
  PyDistributedRenderer(std::shared_ptr<MpiSession> session, const std::string& backend)
      : session_(std::move(session)) {
    const Backend b = backendOf(backend);
    py::gil_scoped_release nogil;
    renderer_ = std::make_unique<DistributedRenderer>(*session_, b);
  }

  // The Image on rank 0, None on the others.
  py::object render(const PyDistributedVolume& volume, const RenderArgs& args) {
    if (volume.session != session_) {
      throw Error(ErrorKind::Usage, "DistributedRenderer.render: the volume is another session's");
    }
    const RenderRequest req = makeRequest(volume, args);
    PyImage out;
    DistributedStats stats;
    {
      py::gil_scoped_release nogil;
      std::lock_guard<std::mutex> lock(mutex_);
      if (volume.volume != current_) {
        current_.reset();
        renderer_->setVolume(volume.volume);
        current_ = volume.volume;
      }
      out.linear = renderer_->render(req.camera, req.tf, req.options, &stats);
      if (session_->rank() == 0 && req.asUint8) out.srgb8 = toSrgba8(out.linear);
    }
    if (session_->rank() != 0) return py::none();
    out.asUint8 = req.asUint8;
    out.stats = distributedStatsDict(stats);
    return py::cast(std::move(out));
  }

  // Under the lock, as Renderer's: the local renderer may name its device while it renders.
  std::string backend() {
    return lockedWithoutGil(mutex_, [this] { return renderer_->backendName(); });
  }
  std::string device() {
    return lockedWithoutGil(mutex_, [this] { return renderer_->deviceName(); });
  }

 private:
  std::shared_ptr<MpiSession> session_;
  std::unique_ptr<DistributedRenderer> renderer_;
  std::mutex mutex_;
  std::shared_ptr<const DistributedVolume> current_;
};

py::tuple dimsTuple(const Dims& d) {
  return py::make_tuple(d.x, d.y, d.z);
}

void bindSession(py::module_& m) {
  py::class_<MpiSession, std::shared_ptr<MpiSession>>(m, "MpiSession", R"doc(
MpiSession(comm=None): run the script under mpirun.
- MpiSession(): this process's MPI over all ranks (MPI_Init unless mpi4py or another library did
  it; finalised at interpreter exit). Every such call returns the same session.
- MpiSession(comm): over an mpi4py communicator, a group of the ranks (e.g. comm.Split(...), to
  render several volumes side by side); mpi4py owns MPI. Collective over that group.
Either works on its own duplicate of the communicator: volcast's messages never meet yours.
)doc")
      .def(py::init(&sessionOn), py::arg("comm") = py::none())
      .def_property_readonly("rank", &MpiSession::rank)
      .def_property_readonly("size", &MpiSession::size)
      .def_property_readonly("local_rank", &MpiSession::localRank, "The rank among this host's.")
      .def_property_readonly("local_size", &MpiSession::localSize);
  // Before the interpreter tears the module down, while MPI may still be called.
  py::module_::import("atexit").attr("register")(py::cpp_function([] {
    sessionSlot().reset();
    sessionReleased() = true;
  }));
}

void bindDistributedVolume(py::module_& m) {
  py::class_<PyDistributedVolume>(m, "DistributedVolume", R"doc(
This rank's share of a volume split over the session's ranks (volcast.distribute).
)doc")
      .def_property_readonly(
          "dims", [](const PyDistributedVolume& v) { return dimsTuple(v.volume->whole); },
          "The whole volume's (x, y, z).")
      .def_property_readonly(
          "part_dims",
          [](const PyDistributedVolume& v) { return dimsTuple(v.volume->part->dims()); },
          "This rank's voxels, ghost layers included.")
      .def_property_readonly(
          "bricks", [](const PyDistributedVolume& v) { return v.volume->bricks; },
          "Every rank's cells: (lo.x, lo.y, lo.z, hi.x, hi.y, hi.z).")
      .def_property_readonly("ghost", [](const PyDistributedVolume& v) { return v.volume->ghost; })
      .def_property_readonly(
          "ranged", [](const PyDistributedVolume& v) { return v.volume->ranged; },
          "True when every rank read only its part (else rank 0 read and sent them).")
      .def_property_readonly(
          "reading", [](const PyDistributedVolume& v) { return v.volume->reading; },
          "How the parts were read, and why not in ranges.")
      .def_property_readonly(
          "value_range",
          [](const PyDistributedVolume& v) {
            return py::make_tuple(v.volume->range.min, v.volume->range.max);
          },
          "The whole volume's (min, max) of finite values.")
      .def_property_readonly(
          "non_finite", [](const PyDistributedVolume& v) { return v.volume->nonFinite; },
          "NaN/Inf voxels of the whole volume, rendered as its minimum.")
      .def_property_readonly("spacing",
                             [](const PyDistributedVolume& v) { return tuple3(v.volume->spacing); })
      .def_property_readonly("origin",
                             [](const PyDistributedVolume& v) { return tuple3(v.volume->origin); })
      .def_property_readonly("source",
                             [](const PyDistributedVolume& v) { return v.volume->source; });
}

void bindDistributedRenderer(py::module_& m) {
  py::class_<PyDistributedRenderer> cls(m, "DistributedRenderer", R"doc(
DistributedRenderer(session, backend="cpu"): each rank renders its part with a local renderer
("cpu", "cuda": the rank's local GPU, or "auto"); IceT composites the images onto rank 0.
)doc");
  cls.def(py::init<std::shared_ptr<MpiSession>, const std::string&>(), py::arg("session"),
          py::arg("backend") = "cpu")
      .def_property_readonly("backend", &PyDistributedRenderer::backend)
      .def_property_readonly("device", &PyDistributedRenderer::device);
  defRender<decltype(cls), PyDistributedRenderer, PyDistributedVolume>(cls, R"doc(
Collective: every rank calls it with the same arguments. Renderer.render's arguments and
defaults; the camera defaults to Camera.orbit(volume, 30, 20) of the whole volume and the TF's
window to its value range. Returns the composited Image on rank 0 (image.stats: ranks, total_ms,
render_ms_max/min, composite_wall_ms, icet_ms, bytes_sent_max/total, local: rank 0's own render)
and None on the other ranks. With early termination on, a pixel may differ from one process's by
up to 1 - termination (each rank stops on its own); termination=1 gives one process's image.
)doc");
}

}  // namespace

const Volume& framedVolume(const py::object& volume) {
  if (py::isinstance<PyVolume>(volume)) return *volume.cast<const PyVolume&>().volume;
  if (py::isinstance<PyDistributedVolume>(volume)) {
    return volume.cast<const PyDistributedVolume&>().geometry;
  }
  throw py::type_error("expected a Volume or a DistributedVolume");
}

void bindDistributed(py::module_& m) {
  bindSession(m);
  bindDistributedVolume(m);
  bindDistributedRenderer(m);
  m.def("distribute", &distribute, py::arg("session"), py::arg("source"), py::kw_only(),
        py::arg("format") = py::none(), py::arg("dims") = py::none(), py::arg("dtype") = py::none(),
        py::arg("spacing") = py::none(), py::arg("endian") = "little", py::arg("header_bytes") = 0,
        py::arg("ghost") = py::none(), py::arg("root_only") = false, R"doc(
Collective: splits a volume into one brick per rank (a k-d split of its cells) and gives this
rank its part with ghost layers. source: a path (load()'s formats and arguments; raw and NRRD
files are read in ranges by every rank, others by rank 0, which sends the parts), or a Volume
that every rank holds (each copies its part out), or with root_only=True one that only rank 0
holds (the other ranks may pass None; rank 0 sends the parts). ghost: voxel layers around each
part (default 3: every mode at steps up to 1 voxel; an isosurface at a larger step needs
2 + ceil(step)). Returns a DistributedVolume.
)doc");
  m.def("distributed_built", &distributedBuilt,
        "True when this build has MPI rendering (MpiSession, distribute, DistributedRenderer).");
}

}  // namespace volcast::python
