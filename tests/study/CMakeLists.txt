# tests of study/
