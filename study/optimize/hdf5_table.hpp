// A compound HDF5 table with columns chosen at run time (int8, int32, float64, UTF-8 string):
// the /evaluations and /optimization/{variables,terms,constraints} tables of an optimisation
// (layout: results/README.md). Chunked with an unlimited size, so rows can be appended as they
// come; every field sits in an 8-byte slot in memory and is packed in the file.
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include <hdf5.h>

namespace tkasim::study::h5 {

enum class ColumnType { Int8, Int32, Float64, String };

struct TableColumn {
  std::string name;
  ColumnType type = ColumnType::Float64;
};

// One cell: integers as int64, floats as double, strings as std::string.
using Cell = std::variant<std::int64_t, double, std::string>;
using TableRow = std::vector<Cell>;  // one cell per column, in column order

// Creates (replacing an existing one) the table `name` under `location` with these rows.
void createTable(hid_t location, const std::string& name, const std::vector<TableColumn>& columns,
                 const std::vector<TableRow>& rows);
// Appends rows at the end of an existing table created with the same columns.
void appendTableRows(hid_t location, const std::string& name,
                     const std::vector<TableColumn>& columns, const std::vector<TableRow>& rows);
// The columns (names and types) of a table; throws std::runtime_error for a type it cannot read.
std::vector<TableColumn> readTableColumns(hid_t location, const std::string& name);
// Reads the named columns of every row (HDF5 matches compound fields by name); a column the
// table lacks is an error (std::runtime_error).
std::vector<TableRow> readTableRows(hid_t location, const std::string& name,
                                    const std::vector<TableColumn>& columns);

}  // namespace tkasim::study::h5
