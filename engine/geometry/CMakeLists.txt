target_sources(tkasim_engine PRIVATE
  bivariate_polynomial.cpp
  convex_hull.cpp
  height_surface.cpp
  point_cloud.cpp
  surface_fit.cpp
)
