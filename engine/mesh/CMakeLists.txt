# sources of engine/mesh: STL import, region selection, point clouds and surface fits from meshes
target_sources(tkasim_engine PRIVATE
  stl_mesh.cpp
  mesh_region.cpp
  mesh_cloud.cpp
  mesh_surface_fit.cpp
)
