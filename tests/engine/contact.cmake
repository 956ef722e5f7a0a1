# tests of engine/contact
tkasim_add_test(contact_law_test SOURCES contact_law_test.cpp LIBS tkasim_engine tkasim_test_support)
tkasim_add_test(contact_pair_test SOURCES contact_pair_test.cpp LIBS tkasim_engine tkasim_test_support)
