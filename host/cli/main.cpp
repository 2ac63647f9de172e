// The `triview` command line. Exit codes: 0 done, 1 runtime failure (OpenCL, GL, I/O),
// 2 bad input or usage.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "bake/edt.hpp"
#include "bench/bake_bench.hpp"
#include "bench/crowd_bench.hpp"
#include "bench/edt_bench.hpp"
#include "bench/kernel_ab_bench.hpp"
#include "bench/raster_bench.hpp"
#include "bench/trace_bench.hpp"
#include "display/viewer.hpp"
#include "host/cl/cl_context.hpp"
#include "host/cl/cl_devices.hpp"
#include "host/cl/cl_error.hpp"
#include "host/cli/bake_command.hpp"
#include "host/cli/billboard_command.hpp"
#include "host/cli/compare_command.hpp"
#include "host/cli/demo.hpp"
#include "host/cli/gl_render_command.hpp"
#include "host/cli/render_command.hpp"
#include "host/core/errors.hpp"
#include "host/core/units.hpp"
#include "version.hpp"

namespace triview {
namespace {

int list_devices() {
  const std::vector<DeviceEntry> devices = enumerate_devices();
  if (devices.empty()) {
    std::cerr << "triview: " << no_opencl_message() << "\n";
    return kExitRuntime;
  }
  const DeviceEntry chosen = select_device("");
  for (const DeviceEntry& entry : devices) {
    const DeviceInfo& d = entry.info;
    const bool is_default =
        chosen.info.platform_index == d.platform_index && chosen.info.device_index == d.device_index;
    std::cout << d.platform_index << ":" << d.device_index << "  " << d.name << "  [" << d.type << "]"
              << (is_default ? "  (default)" : "") << "\n"
              << "     platform       " << d.platform_name << " (" << d.platform_version << ")\n"
              << "     driver         " << d.driver_version << "\n"
              << "     OpenCL C       " << d.opencl_c_version << "\n"
              << "     compute units  " << d.compute_units << "\n"
              << "     global memory  " << mebibytes(d.global_memory) << " (" << mebibytes(d.max_allocation)
              << " per buffer)\n"
              << "     local memory   " << (d.local_memory >> 10) << " KiB\n"
              << "     work-group     " << d.max_work_group_size << " work-items at most\n"
              << "     int64 atomics  " << (d.int64_atomics ? "yes" : "no") << "\n"
              << "     fp16           " << (d.fp16 ? "yes" : "no") << "\n"
              << "     fp64           " << (d.fp64 ? "yes" : "no") << "\n";
  }
  return kExitOk;
}

int run(int argc, char** argv) {
  CLI::App app{"triview: 3-view impostors and impostor crowds, on OpenCL with a GL display layer"};
  app.set_version_flag("--version", std::string("triview ") + kVersion);
  app.require_subcommand(1);
  std::string device_spec;
  app.add_option("--device", device_spec,
                 "OpenCL device: P:D (platform:device index), cpu, gpu, or part of a name; "
                 "default $TRIVIEW_DEVICE, else the first CPU device")
      ->envname("TRIVIEW_DEVICE");

  CLI::App* devices = app.add_subcommand("devices", "List OpenCL platforms and devices with their limits");

  CLI::App* demo = app.add_subcommand(
      "demo",
      "Render a built-in default scene to a picture: the crowd, or 3-view impostors of the project's meshes");
  std::string demo_output = "triview-demo.png", demo_scene_name = "crowd";
  int demo_size = 0;
  demo->add_option("--scene", demo_scene_name, "crowd (16,384 walking figures) or impostors")
      ->capture_default_str()
      ->check(CLI::IsMember({"crowd", "impostors"}));
  demo->add_option("-o,--output", demo_output, "Output image (png, exr, tif, jpg)")->capture_default_str();
  demo->add_option("--size", demo_size,
                   "Picture width in pixels, 16 to 8192 (default: crowd 1280x720, impostors 512x512)");

  CLI::App* bake = app.add_subcommand(
      "bake", "Bake a mesh (.gltf .glb .obj .ply, or builtin:NAME) into a 3-view impostor");
  BakeCommand bake_command;
  std::string bake_output;
  bake->add_option("input", bake_command.input,
                   "Mesh file, or builtin:NAME (sphere, torus, interlocked_tori, "
                   "truncated_sphere, thin_plate, aircraft, tree)")
      ->required();
  bake->add_option("-o,--output", bake_output, "Impostor file to write (.exr)")->required();
  bake->add_option("--res", bake_command.parameters.resolution, "Texels along the box's longest side")
      ->capture_default_str();
  bake->add_option("--radius", bake_command.parameters.radius, "Cylinder radius r in texels")
      ->capture_default_str();
  bake->add_option("--epsilon", bake_command.parameters.epsilon, "Bias of the interval tests, in texels")
      ->capture_default_str();
  bake->add_flag("--cube", bake_command.parameters.cube, "Bake in the paper's cube instead of the tight box");
  bake->add_flag("--true-impostor", bake_command.true_impostor,
                 "Bake the True Impostors baseline instead: depth-peeled layers along z");
  bake->add_option("--layers", bake_command.layers, "Depth layers of --true-impostor, a multiple of 4")
      ->capture_default_str();
  BillboardBakeCommand billboard_command;
  bool billboard = false;
  bake->add_flag("--billboard", billboard,
                 "Bake an animated billboard atlas (crowds) instead: the posed model from slices x stacks "
                 "directions for each frame");
  bake->add_option("--slices", billboard_command.parameters.slices, "--billboard: views around the vertical")
      ->capture_default_str();
  bake->add_option("--stacks", billboard_command.parameters.stacks, "--billboard: views of elevation")
      ->capture_default_str();
  bake->add_option("--frames", billboard_command.parameters.frames,
                   "--billboard: frames over the animation cycle")
      ->capture_default_str();
  bake->add_option("--cell", billboard_command.parameters.cell, "--billboard: texels per view side")
      ->capture_default_str();
  bake->add_flag("--hemisphere", billboard_command.parameters.hemisphere,
                 "--billboard: stacks over the upper hemisphere only");
  bake->add_option("--height", billboard_command.height, "--billboard: the model is scaled to this height")
      ->capture_default_str();
  bake->add_option("--animation", billboard_command.animation,
                   "--billboard: the glTF animation to bake, by name or index (default: the first)");

  CLI::App* render = app.add_subcommand("render", "Render a scene file on the compute path");
  RenderCommand render_command;
  std::string render_scene, render_output, render_heat_map;
  int render_width = 0, render_height = 0;
  render->add_option("scene", render_scene, "Scene file (.json)")->required();
  render
      ->add_option("-o,--output", render_output,
                   "Image to write: .png (8-bit colour) or .exr (float, all outputs)")
      ->required();
  render->add_option("--width", render_width, "Override the camera's width")->check(CLI::Range(1, 16384));
  render->add_option("--height", render_height, "Override the camera's height")->check(CLI::Range(1, 16384));
  render->add_option("--repeat", render_command.repeat, "Frames timed for --stats, after one warm-up")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  render->add_flag("--stats", render_command.stats,
                   "Print pass times, the kernel variant and iteration statistics");
  render->add_option("--heat-map", render_heat_map,
                     "Also write the iteration heat map (the paper's figure 12)");
  std::string render_path = "compute", gl_backend = "auto";
  GlRenderOptions gl_render;
  render->add_option("--path", render_path, "compute (OpenCL) or raster (OpenGL)")
      ->capture_default_str()
      ->check(CLI::IsMember({"compute", "raster"}));
  render->add_flag("--present", gl_render.present,
                   "Route the frame through the GL display layer (texture, full-screen pass, read back)");
  app.add_option("--gl", gl_backend,
                 "GL context: auto (EGL, then OSMesa), egl or osmesa; default $TRIVIEW_GL")
      ->envname("TRIVIEW_GL")
      ->capture_default_str();

  CLI::App* compare = app.add_subcommand(
      "compare", "Render a scene on the compute path, the raster path and as geometry; compare the images");
  CompareCommand compare_command;
  std::string compare_scene, compare_dir = compare_command.output_dir.string();
  compare->add_option("scene", compare_scene, "Scene file (.json); every object needs a mesh")->required();
  compare->add_option("-o,--output", compare_dir, "Directory for the images")->capture_default_str();
  compare->add_option("--repeat", compare_command.repeat, "Timed frames per path, after one warm-up")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));

  CLI::App* view = app.add_subcommand("view",
                                      "Open a window on a scene (or a playing crowd): orbit, switch compute "
                                      "/ raster / geometry (keys 1 2 3), "
                                      "timings");
  ViewCommand view_command;
  std::string view_scene, view_screenshot;
  view->add_option("scene", view_scene, "Scene file (.json)")->required();
  view->add_option("--path", view_command.path, "The first frame's path: compute, raster or geometry")
      ->capture_default_str()
      ->check(CLI::IsMember({"compute", "raster", "geometry"}));
  view->add_option("--frames", view_command.frames,
                   "Close after this many frames (0: when the window closes)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  view->add_option("--orbit", view_command.orbit_deg, "Turn the camera this many degrees each frame")
      ->capture_default_str();
  view->add_option("--screenshot", view_screenshot, "Write the last frame's window contents (with --frames)");
  bool view_no_hud = false;
  view->add_flag("--no-hud", view_no_hud, "No path and frame time in the top-left corner");
  render->add_option("--frame", render_command.frame, "Scene time as a frame number (crowds move with it)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1 << 30));
  render->add_option("--frames", render_command.frames,
                     "Batch: render frames A-B (or A) to -o, a name with a %04d-style number");
  render->add_option("--shard", render_command.shard,
                     "Batch: render part i of n (0-based) of the frames, for job arrays");
  render->add_flag("--overwrite", render_command.overwrite, "Batch: render frames that already exist");

  CLI::App* info = app.add_subcommand("info",
                                      "Describe an impostor file (3-view or True Impostors) or a billboard "
                                      "atlas: metadata, coverage, memory");
  std::string info_file;
  info->add_option("file", info_file, "Impostor file (.exr)")->required();

  CLI::App* bench = app.add_subcommand("bench", "Benchmarks against peer implementations");
  bench->require_subcommand(1);
  CLI::App* bench_edt = bench->add_subcommand("edt", "OpenCL distance transform against OpenCV's exact one");
  bench::EdtBenchOptions edt_options;
  std::string edt_csv;
  bench_edt->add_option("--csv", edt_csv, "Also write the results as CSV to this file");
  bench_edt->add_option("--repeat", edt_options.repeats, "Timed runs per case (after one warm-up)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  bench_edt->add_option("--sizes", edt_options.sizes, "Mask sizes (square)")
      ->capture_default_str()
      ->check(CLI::Range(1, TRIVIEW_EDT_MAX_SIDE));

  CLI::App* bench_bake =
      bench->add_subcommand("bake", "Bake times of a mesh at several resolutions, by stage");
  bench::BakeBenchOptions bake_options;
  std::string bake_mesh, bake_csv;
  bench_bake->add_option("--mesh", bake_mesh, "Mesh to bake (default ../shared/models/stanford-bunny.obj)");
  bench_bake->add_option("--res", bake_options.resolutions, "Resolutions")
      ->capture_default_str()
      ->check(CLI::Range(1, 16384));
  bench_bake->add_option("--repeat", bake_options.repeats, "Timed bakes per resolution (after one warm-up)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  bench_bake->add_option("--csv", bake_csv, "Also write the results as CSV to this file");

  CLI::App* bench_trace =
      bench->add_subcommand("trace", "The tracer by impostor resolution and mode, beside Embree on the mesh");
  bench::TraceBenchOptions trace_options;
  std::vector<std::string> trace_meshes;
  std::string trace_csv;
  bench_trace->add_option("--mesh", trace_meshes, "Meshes to trace (default the shared bunny and F-16)");
  bench_trace->add_option("--res", trace_options.resolutions, "Impostor resolutions")
      ->capture_default_str()
      ->check(CLI::Range(1, 16384));
  bench_trace->add_option("--radius", trace_options.radius, "Cylinder radius of the 3-view bakes, texels")
      ->capture_default_str();
  bench_trace->add_option("--linear-steps", trace_options.linear_steps, "True Impostors linear step counts")
      ->capture_default_str();
  bench_trace->add_option("--size", trace_options.size, "Frame width and height")
      ->capture_default_str()
      ->check(CLI::Range(1, 16384));
  bench_trace->add_option("--repeat", trace_options.repeats, "Timed frames per case (after one warm-up)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  bench_trace->add_option("--csv", trace_csv, "Also write the results as CSV to this file");

  CLI::App* bench_raster = bench->add_subcommand(
      "raster", "Geometry, compute 3-view and raster 3-view, one model and 100 in a frame, as ratios");
  bench::RasterBenchOptions raster_options;
  std::vector<std::string> raster_meshes;
  std::string raster_csv;
  bench_raster->add_option("--mesh", raster_meshes, "Meshes to draw (default the shared bunny and F-16)");
  bench_raster->add_option("--count", raster_options.counts, "Instances per frame, on a square grid")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  bench_raster->add_option("--res", raster_options.resolution, "Impostor resolution")
      ->capture_default_str()
      ->check(CLI::Range(1, 16384));
  bench_raster->add_option("--size", raster_options.size, "Frame width and height")
      ->capture_default_str()
      ->check(CLI::Range(1, 16384));
  bench_raster->add_option("--repeat", raster_options.repeats, "Timed frames per case (after one warm-up)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  bench_raster->add_option("--csv", raster_csv, "Also write the results as CSV to this file");
  CLI::App* bench_crowd =
      bench->add_subcommand("crowd", "N characters at 1280x1024 along a camera path: min / median / max fps");
  bench::CrowdBenchOptions crowd_options;
  std::string crowd_csv;
  bench_crowd->add_option("--counts", crowd_options.counts, "Crowd sizes (space- or comma-separated)")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::Range(0ll, 1ll << 31));
  bench_crowd->add_option("--width", crowd_options.width, "Frame width")
      ->capture_default_str()
      ->check(CLI::Range(1, 16384));
  bench_crowd->add_option("--height", crowd_options.height, "Frame height")
      ->capture_default_str()
      ->check(CLI::Range(1, 16384));
  bench_crowd->add_option("--frames", crowd_options.frames, "Timed frames along the path (after one warm-up)")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  bench_crowd
      ->add_option("--laps", crowd_options.laps,
                   "Times along the path, both paths in turn; each frame's time is the fastest of its laps")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  bench_crowd->add_option("--model", crowd_options.model, "Character model (a glTF file or builtin:walker)")
      ->capture_default_str();
  bench_crowd
      ->add_option("--magnification", crowd_options.magnification,
                   "crowd.lod.magnification: geometry only where impostors would be magnified this much (0: "
                   "the paper's threshold alone)")
      ->capture_default_str()
      ->check(CLI::Range(0.0f, 1e6f));
  bench_crowd->add_option("--csv", crowd_csv, "Also write the results as CSV to this file");
  CLI::App* bench_kernels = bench->add_subcommand(
      "kernels",
      "Two kernel directories on one crowd scene, frame by frame in turn: per-pass medians and images");
  bench::KernelAbOptions kernels_options;
  std::string kernels_scene, kernels_a, kernels_b, kernels_csv;
  bench_kernels->add_option("scene", kernels_scene, "Scene file with a crowd")->required();
  bench_kernels->add_option("a", kernels_a, "Kernel directory A (as TRIVIEW_KERNEL_DIR)")->required();
  bench_kernels->add_option("b", kernels_b, "Kernel directory B")->required();
  bench_kernels->add_option("--frames", kernels_options.frames, "Timed frames each (after one warm-up)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  bench_kernels->add_option("--csv", kernels_csv, "Also write the results as CSV to this file");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    std::cerr << "Run 'triview --help' for usage.\n";
    return kExitInput;
  }

  if (*devices) return list_devices();
  if (*info) return is_billboard_atlas(info_file) ? run_atlas_info(info_file) : run_info(info_file);
  ClContext cl(device_spec);
  if (*demo) {
    const DemoReport report = run_demo(cl, demo_scene_name, demo_size, demo_output);
    std::printf("wrote %s: %s, %dx%d; setup %.0f ms, frame %.1f ms on %s\n", demo_output.c_str(),
                report.what.c_str(), report.width, report.height, report.setup_ms, report.render_ms,
                report.device.c_str());
    return kExitOk;
  }
  if (*render) {
    render_command.scene = render_scene;
    render_command.output = render_output;
    render_command.heat_map = render_heat_map;
    if (render_width) render_command.width = render_width;
    if (render_height) render_command.height = render_height;
    gl_render.raster = render_path == "raster";
    gl_render.backend = parse_gl_backend(gl_backend);
    if (gl_render.raster || gl_render.present) return run_render_gl(cl, render_command, gl_render);
    return run_render(cl, render_command);
  }
  if (*view) {
    view_command.scene = view_scene;
    view_command.screenshot = view_screenshot;
    view_command.hud = !view_no_hud;
    if (!view_command.screenshot.empty() && view_command.frames == 0)
      throw InputError("--screenshot needs --frames N (the window's last frame is what it writes)");
    return run_view(cl, view_command);
  }
  if (*compare) {
    compare_command.scene = compare_scene;
    compare_command.output_dir = compare_dir;
    compare_command.backend = parse_gl_backend(gl_backend);
    return run_compare(cl, compare_command, std::cout);
  }
  if (*bake && billboard) {
    billboard_command.input = bake_command.input;
    billboard_command.output = bake_output;
    return run_bake_billboard(billboard_command);
  }
  if (*bake) {
    bake_command.output = bake_output;
    return run_bake(cl, bake_command);
  }
  if (*bench_bake) {
    bake_options.mesh = bake_mesh;
    bake_options.csv = bake_csv;
    return bench::run_bake_bench(cl, bake_options, std::cout);
  }
  if (*bench_trace) {
    for (const std::string& mesh : trace_meshes) trace_options.meshes.emplace_back(mesh);
    trace_options.csv = trace_csv;
    return bench::run_trace_bench(cl, trace_options, std::cout);
  }
  if (*bench_raster) {
    for (const std::string& mesh : raster_meshes) raster_options.meshes.emplace_back(mesh);
    raster_options.csv = raster_csv;
    raster_options.backend = parse_gl_backend(gl_backend);
    return bench::run_raster_bench(cl, raster_options, std::cout);
  }
  if (*bench_crowd) {
    crowd_options.csv = crowd_csv;
    crowd_options.progress = ::isatty(STDERR_FILENO);
    return bench::run_crowd_bench(cl, crowd_options, std::cout);
  }
  if (*bench_kernels) {
    kernels_options.scene = kernels_scene;
    kernels_options.a = kernels_a;
    kernels_options.b = kernels_b;
    kernels_options.device = device_spec;
    kernels_options.csv = kernels_csv;
    return bench::run_kernel_ab_bench(kernels_options, std::cout);
  }
  if (*bench_edt) {
    edt_options.csv = edt_csv;
    return bench::run_edt_bench(cl, edt_options, std::cout);
  }
  return kExitOk;
}

}  // namespace
}  // namespace triview

int main(int argc, char** argv) {
  try {
    return triview::run(argc, argv);
  } catch (const triview::InputError& e) {
    std::cerr << "triview: " << e.what() << "\n";
    return triview::kExitInput;
  } catch (const cl::Error& e) {
    std::cerr << "triview: OpenCL: " << triview::describe(e) << "\n";
    return triview::kExitRuntime;
  } catch (const std::exception& e) {
    std::cerr << "triview: " << e.what() << "\n";
    return triview::kExitRuntime;
  }
}
