#include "display/raster/raster_crowd.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <glm/gtc/type_ptr.hpp>

#include "display/raster/raster_frame.hpp"
#include "host/core/clock.hpp"
#include "host/core/errors.hpp"

namespace triview {
namespace {

// The 8-bit quantization the compute path uploads its atlas, vertex colours and textures in,
// so that both paths start from the same bytes.
std::array<std::uint8_t, 4> rgba8(glm::vec4 c) {
  std::array<std::uint8_t, 4> out{};
  for (int k = 0; k < 4; ++k) out[k] = std::uint8_t(std::lround(std::clamp(c[k], 0.0f, 1.0f) * 255));
  return out;
}

GlTexture upload_rgba8(GLenum internal_format, GLenum format, int width, int height,
                       const std::vector<std::array<std::uint8_t, 4>>& texels) {
  GlTexture t = make_texture(internal_format, width, height);
  gl::glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl::glTextureSubImage2D(t.get(), 0, 0, 0, width, height, format, GL_UNSIGNED_BYTE, texels.data());
  return t;
}

GlslDefines crowd_defines(const Scene& scene, const CrowdPasses& passes) {
  GlslDefines d = raster_defines(scene);
  d["TEXTURE"] = "1";  // the crowd's albedo is always its own
  d["TINT"] = scene.crowd->color ? "1" : "0";
  // Animated exactly when the compute path compiles ANIMATED=1.
  d["ANIMATED"] = passes.animated() ? "1" : "0";
  d["CROWD_SCALE"] = scene.crowd->scaled() ? "1" : "0";
  d["CROSSFADE"] = crowd_fade_band(scene) > 0 ? "1" : "0";
  return d;
}

}  // namespace

RasterCrowd::RasterCrowd(std::shared_ptr<CrowdPasses> shared, const Scene& scene)
    : passes_(std::move(shared)),
      scene_(scene),
      ground_(make_program("glsl/fullscreen.vert.glsl", "glsl/raster_crowd_ground.frag.glsl",
                           crowd_defines(scene, *passes_))),
      billboards_(make_program("glsl/raster_crowd_billboard.vert.glsl",
                               "glsl/raster_crowd_billboard.frag.glsl", crowd_defines(scene, *passes_))),
      mesh_(make_program("glsl/raster_crowd_mesh.vert.glsl", "glsl/raster_crowd_mesh.frag.glsl",
                         crowd_defines(scene, *passes_))),
      empty_(make_vertex_array()),
      mesh_vao_(make_vertex_array()),
      target_(scene.camera.width, scene.camera.height) {
  if (!scene.crowd) throw RuntimeError("RasterCrowd needs a crowd scene");
  const CrowdAssets& assets = passes_->assets();
  const BillboardAtlas& atlas = assets.atlas;
  std::vector<std::array<std::uint8_t, 4>> color(atlas.color.size()), normal(atlas.color.size());
  for (std::size_t t = 0; t < atlas.color.size(); ++t) {
    color[t] = rgba8(atlas.color[t]);
    normal[t] = rgba8(glm::vec4(atlas.normal[t] * 0.5f + 0.5f, 1.0f));
  }
  atlas_color_ = upload_rgba8(GL_RGBA8UI, GL_RGBA_INTEGER, atlas.width(), atlas.height(), color);
  atlas_normal_ = upload_rgba8(GL_RGBA8UI, GL_RGBA_INTEGER, atlas.width(), atlas.height(), normal);
  stack_v_ = make_buffer(atlas.stack_v.data(), atlas.stack_v.size() * sizeof(glm::vec2));

  // The posed frames as one buffer each of positions and normals, read by vertex id.
  std::vector<glm::vec4> positions, normals;
  for (const Mesh& m : assets.poses)
    for (std::size_t v = 0; v < m.vertex_count(); ++v)
      positions.emplace_back(m.positions[v], 1.0f), normals.emplace_back(m.normals[v], 0.0f);
  positions_ = make_buffer(positions.data(), positions.size() * sizeof(glm::vec4));
  normals_ = make_buffer(normals.data(), normals.size() * sizeof(glm::vec4));

  // Per bind vertex its uv and colour (material times vertex colour, the last material to
  // name the vertex winning, as on the compute path); triangles grouped by texture.
  const Mesh& bind = assets.poses.front();
  struct Vertex {
    float uv[2];
    float albedo[3];
  };
  std::vector<Vertex> vertices(bind.vertex_count(), Vertex{{0, 0}, {1, 1, 1}});
  for (std::size_t v = 0; v < bind.vertex_count() && v < bind.uvs.size(); ++v)
    vertices[v].uv[0] = bind.uvs[v].x, vertices[v].uv[1] = bind.uvs[v].y;
  std::vector<int> texture_of(bind.triangle_count());
  for (std::size_t t = 0; t < bind.triangle_count(); ++t) {
    const Material& material = bind.materials[bind.triangle_material[t]];
    for (int k = 0; k < 3; ++k) {
      const unsigned v = bind.triangles[t][k];
      const auto c = rgba8(material.base_color * bind.colors[v]);
      for (int i = 0; i < 3; ++i) vertices[v].albedo[i] = float(c[i]) / 255.0f;
    }
    texture_of[t] =
        material.texture >= 0 && bind.textures[material.texture].width > 0 ? material.texture : -1;
  }
  std::vector<GLuint> indices;
  for (int texture = -1; texture < int(bind.textures.size()); ++texture) {
    Batch batch{int(indices.size()), 0, texture};
    for (std::size_t t = 0; t < bind.triangle_count(); ++t)
      if (texture_of[t] == texture)
        for (int k = 0; k < 3; ++k) indices.push_back(bind.triangles[t][k]);
    batch.index_count = int(indices.size()) - batch.first_index;
    if (batch.index_count) batches_.push_back(batch);
  }
  for (const Texture& texture : bind.textures) {
    const int w = std::max(1, texture.width), h = std::max(1, texture.height);
    std::vector<std::array<std::uint8_t, 4>> texels(std::size_t(w) * h, rgba8(glm::vec4(1)));
    for (std::size_t i = 0; i < texture.texels.size() && i < texels.size(); ++i)
      texels[i] = rgba8(texture.texels[i]);
    GlTexture t = upload_rgba8(GL_RGBA8, GL_RGBA, w, h, texels);
    gl::glTextureParameteri(t.get(), GL_TEXTURE_WRAP_S, GL_REPEAT);
    gl::glTextureParameteri(t.get(), GL_TEXTURE_WRAP_T, GL_REPEAT);
    textures_.push_back(std::move(t));
  }
  vertices_ = make_buffer(vertices.data(), vertices.size() * sizeof(Vertex));
  indices_ = make_buffer(indices.data(), indices.size() * sizeof(GLuint));
  const GLuint vao = mesh_vao_.get();
  gl::glVertexArrayVertexBuffer(vao, 0, vertices_.get(), 0, sizeof(Vertex));
  gl::glVertexArrayElementBuffer(vao, indices_.get());
  gl::glEnableVertexArrayAttrib(vao, 0);
  gl::glVertexArrayAttribFormat(vao, 0, 2, GL_FLOAT, GL_FALSE, offsetof(Vertex, uv));
  gl::glVertexArrayAttribBinding(vao, 0, 0);
  gl::glEnableVertexArrayAttrib(vao, 1);
  gl::glVertexArrayAttribFormat(vao, 1, 3, GL_FLOAT, GL_FALSE, offsetof(Vertex, albedo));
  gl::glVertexArrayAttribBinding(vao, 1, 0);
  set_uniforms();
  gl::check_errors("uploading the crowd to GL");
}

void RasterCrowd::set_uniforms() {
  const CrowdFrame f = passes_->frame_params(scene_.camera);
  for (const GlProgram* p : {&ground_, &billboards_, &mesh_}) {
    const GLuint program = p->get();
    set_frame_uniforms(program, scene_);
    auto location = [program](const char* name) { return gl::glGetUniformLocation(program, name); };
    gl::glProgramUniform1i(program, location("crowd_slices"), f.slices);
    gl::glProgramUniform1i(program, location("crowd_stacks"), f.stacks);
    gl::glProgramUniform1i(program, location("crowd_frames"), f.frames);
    gl::glProgramUniform1i(program, location("crowd_cell"), f.cell);
    gl::glProgramUniform1i(program, location("crowd_vertices"), f.vertices);
    gl::glProgramUniform1i(program, location("crowd_list_capacity"), f.list_capacity);
    gl::glProgramUniform1i(program, location("crowd_seed"), GLint(f.seed));
    gl::glProgramUniform1i(program, location("crowd_ground"), f.ground);
    gl::glProgramUniform1f(program, location("crowd_center_y"), f.center_y);
    gl::glProgramUniform1f(program, location("crowd_half_width"), f.half_width);
    gl::glProgramUniform1f(program, location("crowd_elevation_min"), f.elevation_min);
    gl::glProgramUniform1f(program, location("crowd_elevation_step"), f.elevation_step);
    gl::glProgramUniform3fv(program, location("crowd_ground_color"), 1, f.ground_color);
    gl::glProgramUniform1f(program, location("crowd_scale_min"), f.scale_min);
    gl::glProgramUniform1f(program, location("crowd_scale_range"), f.scale_range);
  }
}

void RasterCrowd::set_camera(const Camera& camera) {
  if (camera.width != scene_.camera.width || camera.height != scene_.camera.height)
    throw RuntimeError("the raster path's image size is fixed when it is built");
  scene_.camera = camera;
  set_uniforms();
}

void RasterCrowd::render(int frame, Framebuffer& fb, PassTimes* times) {
  auto start = Clock::now();
  passes_->advance_to(frame);
  counts_ = passes_->select(scene_.camera);
  if (times) *times = {{"1-4 OpenCL", ms_since(start), "update, LOD map, detail, expansion"}};

  start = Clock::now();
  // The pass buffers as the OpenCL passes left them: every character's state and the shared
  // list (impostors from the front, geometry from the back).
  const std::vector<CrowdCharacter> characters = passes_->characters();
  const std::vector<std::int32_t> list = passes_->list();
  characters_ = make_buffer(characters.data(), characters.size() * sizeof(CrowdCharacter));
  list_ = make_buffer(list.data(), list.size() * sizeof(std::int32_t));
  const bool fade = crowd_fade_band(scene_) > 0;
  if (fade) {  // the tier bytes, read four to a uint (raster_crossfade.glsl)
    std::vector<std::uint8_t> words = passes_->tiers();
    words.resize((words.size() + 4) / 4 * 4, 0);
    tier_bytes_ = make_buffer(words.data(), words.size());
  }
  if (times) times->push_back({"share", ms_since(start), "characters and list read back, given to GL"});

  start = Clock::now();
  target_.bind_and_clear(scene_.render.background, scene_.camera.far_plane);
  gl::glEnable(GL_DEPTH_TEST);
  gl::glDepthFunc(GL_LESS);
  gl::glDisable(GL_CULL_FACE);  // ground and billboards: two-sided
  gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, characters_.get());
  gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 4, list_.get());
  gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 5, stack_v_.get());
  gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 6, positions_.get());
  gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 7, normals_.get());
  if (fade) {
    gl::glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 9, tier_bytes_.get());
    for (GLuint program : {billboards_.get(), mesh_.get()})
      gl::glProgramUniform1i(program, gl::glGetUniformLocation(program, "frame_index"), frame);
  }
  gl::glBindVertexArray(empty_.get());
  gl::glUseProgram(ground_.get());
  gl::glDrawArrays(GL_TRIANGLES, 0, 3);
  if (counts_.impostors) {
    gl::glUseProgram(billboards_.get());
    gl::glBindTextureUnit(0, atlas_color_.get());
    gl::glBindTextureUnit(1, atlas_normal_.get());
    // In list order, so that of two fragments at one depth the lower id wins, as on the
    // compute path.
    gl::glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(counts_.impostors));
  }
  if (counts_.geometry) {
    // A closed mesh's back faces are skipped, as on the compute path.
    if (passes_->assets().closed) {
      gl::glEnable(GL_CULL_FACE);
      gl::glFrontFace(passes_->assets().closed > 0 ? GL_CCW : GL_CW);
      gl::glCullFace(GL_BACK);
    }
    gl::glUseProgram(mesh_.get());
    gl::glBindVertexArray(mesh_vao_.get());
    const GLint textured = gl::glGetUniformLocation(mesh_.get(), "textured");
    for (const Batch& batch : batches_) {
      gl::glProgramUniform1i(mesh_.get(), textured, batch.texture >= 0 ? 1 : 0);
      if (batch.texture >= 0) gl::glBindTextureUnit(0, textures_[batch.texture].get());
      gl::glDrawElementsInstanced(
          GL_TRIANGLES, batch.index_count, GL_UNSIGNED_INT,
          reinterpret_cast<const void*>(std::uintptr_t(batch.first_index) * sizeof(GLuint)),
          GLsizei(counts_.geometry));
    }
    gl::glDisable(GL_CULL_FACE);
  }
  gl::glFinish();
  gl::check_errors("drawing the crowd");
  Outputs outputs = scene_.effects.outputs;
  outputs.iterations = false;  // nothing is marched
  fb = target_.read(outputs);
  if (times)
    times->push_back({"5-6 GL draw", ms_since(start), "ground, billboards, near geometry, read back"});
  start = Clock::now();
  if (outputs.lod) passes_->fill_lod(fb);
  if (times && outputs.lod)
    times->push_back({"lod output", ms_since(start), "each pixel's tier, from its id"});
}

std::string RasterCrowd::variant() const {
  return "GL passes 5-6 | OpenCL passes 1-4 from the build " + passes_->variant();
}

std::vector<std::string> RasterCrowd::summary() const {
  std::vector<std::string> lines = {passes_->counts_line()};
  for (const std::string& s : passes_->skipped()) lines.push_back("skipped     " + s);
  return lines;
}

}  // namespace triview
