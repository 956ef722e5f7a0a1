target_sources(tkasim_engine PRIVATE
  contact_law.cpp
  contact_pair.cpp
)
