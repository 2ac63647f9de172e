#include "display/raster/raster_geometry.hpp"

#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "display/raster/raster_frame.hpp"
#include "host/core/clock.hpp"
#include "host/core/errors.hpp"

namespace triview {
namespace {

struct MeshVertex {  // the attributes of kernels/glsl/raster_mesh.vert.glsl
  float position[3];
  float normal[3];
  float uv[2];
  float albedo[4];
};

// Per instance, the attributes of raster_mesh.vert.glsl: object-to-world and its normal matrix
// by rows, and the id. Per-instance attributes, which llvmpipe fetches far faster per vertex
// than shader storage.
struct InstanceAttributes {
  float to_world[3][4];
  float normal_to_world[3][3];
  std::int32_t id;
};

std::vector<InstanceAttributes> instance_attributes(const Scene& scene) {
  std::vector<InstanceAttributes> out;
  for (const SceneObject& object : scene.objects)
    for (const glm::mat4& to_world : object.instances) {
      InstanceAttributes a{};
      const glm::mat3 normal = glm::transpose(glm::inverse(glm::mat3(to_world)));
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 4; ++c) a.to_world[r][c] = to_world[c][r];  // glm is column-major
        for (int c = 0; c < 3; ++c) a.normal_to_world[r][c] = normal[c][r];
      }
      a.id = std::int32_t(out.size());
      out.push_back(a);
    }
  return out;
}

GlTexture upload_texture(const Texture& texture) {
  GlTexture t = make_texture(GL_RGBA32F, texture.width, texture.height);
  gl::glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl::glTextureSubImage2D(t.get(), 0, 0, 0, texture.width, texture.height, GL_RGBA, GL_FLOAT,
                          texture.texels.data());
  // Bilinear and repeating, as Texture::sample and the bake read it; rows top first there
  // and in GL alike, so v needs no flip.
  gl::glTextureParameteri(t.get(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl::glTextureParameteri(t.get(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl::glTextureParameteri(t.get(), GL_TEXTURE_WRAP_S, GL_REPEAT);
  gl::glTextureParameteri(t.get(), GL_TEXTURE_WRAP_T, GL_REPEAT);
  return t;
}

}  // namespace

RasterGeometry::RasterGeometry(const Scene& scene, const std::vector<Mesh>& meshes)
    : scene_(scene),
      variant_(raster_variant(scene)),
      program_(
          make_program("glsl/raster_mesh.vert.glsl", "glsl/raster_mesh.frag.glsl", raster_defines(scene))),
      empty_(make_vertex_array()),
      target_(scene.camera.width, scene.camera.height) {
  if (meshes.size() != scene.objects.size()) throw RuntimeError("one mesh per scene object expected");
  std::vector<MeshVertex> vertices;
  std::vector<GLuint> indices;
  int instances_so_far = 0;
  for (std::size_t o = 0; o < meshes.size(); ++o) {
    const Mesh& mesh = meshes[o];
    first_instance_.push_back(instances_so_far);
    instances_so_far += int(scene.objects[o].instances.size());
    const int texture_base = int(textures_.size());
    for (const Texture& texture : mesh.textures) textures_.push_back(upload_texture(texture));
    // Triangles grouped by material, so each batch binds one texture; a vertex gets one copy
    // per material that uses it, with the material's colour folded in.
    for (std::size_t m = 0; m < mesh.materials.size(); ++m) {
      Batch batch{int(o), int(indices.size()), 0,
                  mesh.materials[m].texture >= 0 ? texture_base + mesh.materials[m].texture : -1};
      std::vector<GLuint> copy_of(mesh.vertex_count(), ~0u);
      for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
        if (mesh.triangle_material[t] != int(m)) continue;
        for (int k = 0; k < 3; ++k) {
          const unsigned v = mesh.triangles[t][k];
          if (copy_of[v] == ~0u) {
            copy_of[v] = GLuint(vertices.size());
            const glm::vec4 color = mesh.materials[m].base_color * mesh.colors[v];
            vertices.push_back(MeshVertex{{mesh.positions[v].x, mesh.positions[v].y, mesh.positions[v].z},
                                          {mesh.normals[v].x, mesh.normals[v].y, mesh.normals[v].z},
                                          {mesh.uvs[v].x, mesh.uvs[v].y},
                                          {color.r, color.g, color.b, color.a}});
          }
          indices.push_back(copy_of[v]);
        }
      }
      batch.index_count = int(indices.size()) - batch.first_index;
      if (batch.index_count) batches_.push_back(batch);
    }
  }
  Texture white;
  white.width = white.height = 1;
  white.texels = {glm::vec4(1)};
  textures_.push_back(upload_texture(white));
  vertices_ = make_buffer(vertices.data(), vertices.size() * sizeof(MeshVertex));
  indices_ = make_buffer(indices.data(), indices.size() * sizeof(GLuint));
  const GLuint vao = empty_.get();
  gl::glVertexArrayVertexBuffer(vao, 0, vertices_.get(), 0, sizeof(MeshVertex));
  gl::glVertexArrayElementBuffer(vao, indices_.get());
  const GLuint offsets[4] = {offsetof(MeshVertex, position), offsetof(MeshVertex, normal),
                             offsetof(MeshVertex, uv), offsetof(MeshVertex, albedo)};
  const GLint sizes[4] = {3, 3, 2, 4};
  for (GLuint a = 0; a < 4; ++a) {
    gl::glEnableVertexArrayAttrib(vao, a);
    gl::glVertexArrayAttribFormat(vao, a, sizes[a], GL_FLOAT, GL_FALSE, offsets[a]);
    gl::glVertexArrayAttribBinding(vao, a, 0);
  }
  const std::vector<InstanceAttributes> instances = instance_attributes(scene);
  instances_ = make_buffer(instances.data(), instances.size() * sizeof(InstanceAttributes));
  // Binding 1, one step per instance.
  gl::glVertexArrayVertexBuffer(vao, 1, instances_.get(), 0, sizeof(InstanceAttributes));
  gl::glVertexArrayBindingDivisor(vao, 1, 1);
  for (GLuint row = 0; row < 3; ++row) {
    gl::glEnableVertexArrayAttrib(vao, 4 + row);
    gl::glVertexArrayAttribFormat(vao, 4 + row, 4, GL_FLOAT, GL_FALSE,
                                  GLuint(offsetof(InstanceAttributes, to_world) + 16 * row));
    gl::glVertexArrayAttribBinding(vao, 4 + row, 1);
    gl::glEnableVertexArrayAttrib(vao, 7 + row);
    gl::glVertexArrayAttribFormat(vao, 7 + row, 3, GL_FLOAT, GL_FALSE,
                                  GLuint(offsetof(InstanceAttributes, normal_to_world) + 12 * row));
    gl::glVertexArrayAttribBinding(vao, 7 + row, 1);
  }
  gl::glEnableVertexArrayAttrib(vao, 10);
  gl::glVertexArrayAttribIFormat(vao, 10, 1, GL_INT, GLuint(offsetof(InstanceAttributes, id)));
  gl::glVertexArrayAttribBinding(vao, 10, 1);
  set_frame_uniforms(program_.get(), scene_);
  gl::check_errors("uploading meshes to GL");
}

void RasterGeometry::render(int, Framebuffer& fb, PassTimes* times) {
  auto start = Clock::now();
  target_.bind_and_clear(scene_.render.background, scene_.camera.far_plane);
  gl::glEnable(GL_DEPTH_TEST);
  gl::glDepthFunc(GL_LESS);
  gl::glDisable(GL_CULL_FACE);  // two-sided, as the impostors' attributes are
  gl::glUseProgram(program_.get());
  gl::glBindVertexArray(empty_.get());
  for (const Batch& batch : batches_) {
    gl::glBindTextureUnit(0, textures_[batch.texture >= 0 ? batch.texture : textures_.size() - 1].get());
    // The base instance starts the per-instance attributes at the object's first instance.
    gl::glDrawElementsInstancedBaseInstance(
        GL_TRIANGLES, batch.index_count, GL_UNSIGNED_INT,
        reinterpret_cast<const void*>(std::uintptr_t(batch.first_index) * sizeof(GLuint)),
        GLsizei(scene_.objects[batch.object].instances.size()), GLuint(first_instance_[batch.object]));
  }
  gl::glFinish();
  gl::check_errors("drawing meshes");
  const double draw_ms = ms_since(start);
  start = Clock::now();
  fb = target_.read(scene_.effects.outputs);
  fill_lod(fb, [](std::int32_t, int, int) { return TRIVIEW_TIER_GEOMETRY; });
  if (times) *times = {{"draw", draw_ms, ""}, {"read", ms_since(start), ""}};
}

void RasterGeometry::set_camera(const Camera& camera) {
  if (camera.width != scene_.camera.width || camera.height != scene_.camera.height)
    throw RuntimeError("the raster path's image size is fixed when it is built");
  scene_.camera = camera;
  set_frame_uniforms(program_.get(), scene_);
}

}  // namespace triview
