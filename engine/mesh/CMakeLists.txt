# sources of engine/mesh
