# tests of engine/contact
