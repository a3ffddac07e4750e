#include "apps/run/initial_conditions.hpp"

#include "io/snapshot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace apps::run {
namespace {

using engine::Field;

std::string number(double x) {
    std::ostringstream os;
    os.precision(17);
    os << x;
    return os.str();
}

[[noreturn]] void refuse(const std::string& path, const std::string& what) {
    throw std::invalid_argument("--ics " + path + ": " + what);
}

// "PartType0/Velocities[12][1]" for a vector, "PartType0/Masses[12]" for a scalar.
std::string element(const std::string& name, std::size_t row, std::size_t columns,
                    std::size_t column) {
    std::ostringstream os;
    os << "PartType0/" << name << '[' << row << ']';
    if (columns > 1) os << '[' << column << ']';
    return os.str();
}

// io's reading functions throw std::runtime_error naming the file and the
// dataset; for an input file that is bad input, so exit code 2.
template <class F>
auto bad_input_on_error(F&& read) {
    try {
        return read();
    } catch (const std::runtime_error& e) {
        throw std::invalid_argument(std::string("--ics: ") + e.what());
    }
}

std::optional<std::vector<std::size_t>> shape_of(const std::string& path, const std::string& name) {
    return bad_input_on_error([&] { return io::read_dataset_shape(path, name); });
}

std::string shape_text(const std::vector<std::size_t>& shape) {
    if (shape.empty()) return "a scalar";
    std::string s;
    for (std::size_t k = 0; k < shape.size(); ++k)
        s += (k ? " x " : "") + std::to_string(shape[k]);
    return s;
}

// Checks PartType0/<name> is N x columns (N or N x 1 for a scalar) and reads it.
std::vector<double> read_checked(const IcsHeader& h, const std::string& name, std::size_t columns,
                                 const std::string& why) {
    const auto shape = shape_of(h.path, name);
    if (!shape) refuse(h.path, "dataset PartType0/" + name + " is missing (" + why + ")");
    const std::size_t n = h.particles;
    const bool ok = columns == 1 ? (shape->size() == 1 && (*shape)[0] == n) ||
                                       (shape->size() == 2 && (*shape)[0] == n && (*shape)[1] == 1)
                                 : shape->size() == 2 && (*shape)[0] == n && (*shape)[1] == columns;
    if (!ok) {
        std::string want = std::to_string(n);
        if (columns > 1) want += " x " + std::to_string(columns);
        std::string msg = "dataset PartType0/" + name + " is " + shape_text(*shape) +
                          ", expected " + want + " (Coordinates has " + std::to_string(n) +
                          " rows)";
        if (!shape->empty() && (*shape)[0] != n)
            msg += "; first bad index " + std::to_string(std::min((*shape)[0], n));
        refuse(h.path, msg);
    }
    auto values = bad_input_on_error([&] { return io::read_dataset(h.path, name); });
    for (std::size_t k = 0; k < values.size(); ++k)
        if (!std::isfinite(values[k]))
            refuse(h.path, "dataset PartType0/" + name + ": first non-finite value at index " +
                               std::to_string(k / columns) + ": " +
                               element(name, k / columns, columns, k % columns) + " = " +
                               number(values[k]));
    return values;
}

// A vector dataset: N x 3, or N in a 1D file (apps::write_snapshot writes a
// one-component vector, 1D hydro velocities, as a scalar); returned as N x 3.
std::vector<double> read_vector(const IcsHeader& h, const std::string& name,
                                const std::string& why) {
    const auto shape = shape_of(h.path, name);
    const bool scalar_like =
        shape && (shape->size() == 1 || (shape->size() == 2 && (*shape)[1] == 1));
    if (h.dimension != 1 || !scalar_like) return read_checked(h, name, 3, why);
    const auto x = read_checked(h, name, 1, why);
    std::vector<double> v(3 * x.size(), 0.0);
    for (std::size_t i = 0; i < x.size(); ++i)
        v[3 * i] = x[i];
    return v;
}

void require_positive(const IcsHeader& h, const std::string& name,
                      const std::vector<double>& values) {
    for (std::size_t i = 0; i < values.size(); ++i)
        if (!(values[i] > 0))
            refuse(h.path, "dataset PartType0/" + name + ": first non-positive value at index " +
                               std::to_string(i) + ": " + element(name, i, 1, 0) + " = " +
                               number(values[i]) + " (must be > 0)");
}

// Axes past the dimension must be zero: a non-zero value there would be dropped.
void require_zero_past(const IcsHeader& h, const std::string& name, const std::vector<double>& v,
                       int dim, const std::string& why) {
    for (std::size_t i = 0; i < h.particles; ++i)
        for (int c = dim; c < 3; ++c)
            if (v[3 * i + c] != 0.0)
                refuse(h.path, "dataset PartType0/" + name + ": index " + std::to_string(i) +
                                   " has " + element(name, i, 3, c) + " = " + number(v[3 * i + c]) +
                                   " but the file is " + std::to_string(h.dimension) + "D (" + why +
                                   ")");
}

// A starting h for the density iteration where the file has none:
// h = hfact (m / rho_guess)^(1/d), rho_guess the mass in the 3^d cells around
// the particle's cell over their volume, on a grid of cells the size of the
// mean spacing (V / N)^(1/d) times 4^(1/d) (about 4 particles a cell). The
// mean spacing alone is not enough: the engine's start-up lets h grow about
// 1.15x per neighbour rebuild for 8 rebuilds (engine/simulation.cpp), and the
// right state of a Sod tube, 8 times sparser in 1D, needs 4.5x.
template <int Dim>
std::vector<double> guess_smoothing_lengths(const std::vector<double>& x,
                                            const std::vector<double>& m, const IcsHeader& h,
                                            double hfact) {
    const std::size_t n = m.size();
    std::array<double, Dim> lo{}, length{};
    double volume = 1.0;
    for (int d = 0; d < Dim; ++d) {
        lo[d] = 0.0;
        length[d] = h.box_size[d];
        if (!h.periodic) { // the particles' extent: they need not fill the box
            double a = x[d], b = x[d];
            for (std::size_t i = 0; i < n; ++i)
                a = std::min(a, x[3 * i + d]), b = std::max(b, x[3 * i + d]);
            if (b > a) lo[d] = a, length[d] = b - a;
        }
        volume *= length[d];
    }
    const double cell = std::pow(4.0 * volume / static_cast<double>(n), 1.0 / Dim);
    std::array<std::size_t, Dim> cells{};
    std::size_t total = 1;
    for (int d = 0; d < Dim; ++d) {
        cells[d] = std::max<std::size_t>(1, static_cast<std::size_t>(length[d] / cell));
        total *= cells[d];
    }
    auto cell_of = [&](std::size_t i, int d) {
        const double f = (x[3 * i + d] - lo[d]) / length[d];
        const auto c = static_cast<long>(std::floor(f * static_cast<double>(cells[d])));
        return static_cast<std::size_t>(std::clamp<long>(c, 0, static_cast<long>(cells[d]) - 1));
    };
    auto flat = [&](const std::array<std::size_t, Dim>& c) {
        std::size_t k = 0;
        for (int d = Dim - 1; d >= 0; --d)
            k = k * cells[d] + c[d];
        return k;
    };
    std::vector<double> mass(total, 0.0);
    std::vector<std::array<std::size_t, Dim>> home(n);
    for (std::size_t i = 0; i < n; ++i) {
        for (int d = 0; d < Dim; ++d)
            home[i][d] = cell_of(i, d);
        mass[flat(home[i])] += m[i];
    }
    double cell_volume = 1.0;
    int offsets = 1;
    for (int d = 0; d < Dim; ++d) {
        cell_volume *= length[d] / static_cast<double>(cells[d]);
        offsets *= 3;
    }
    std::vector<double> hs(n);
    for (std::size_t i = 0; i < n; ++i) {
        double sum = 0.0;
        int used = 0;
        for (int o = 0; o < offsets; ++o) {
            std::array<std::size_t, Dim> nb{};
            bool inside = true;
            for (int d = 0, rest = o; d < Dim; ++d, rest /= 3) {
                const long nc = static_cast<long>(cells[d]);
                long c = static_cast<long>(home[i][d]) + rest % 3 - 1;
                if (c < 0 || c >= nc) {
                    // Wrapped across a periodic box with at least 3 cells; else left out.
                    if (!h.periodic || nc < 3) inside = false;
                    c = (c + nc) % nc;
                }
                nb[d] = static_cast<std::size_t>(c);
            }
            if (!inside) continue;
            sum += mass[flat(nb)];
            ++used;
        }
        const double rho = sum / (used * cell_volume); // > 0: the particle's own cell counts
        hs[i] = hfact * std::pow(m[i] / rho, 1.0 / Dim);
    }
    return hs;
}

} // namespace

std::optional<std::pair<std::size_t, std::size_t>>
first_duplicate_position(const std::vector<double>& x, std::size_t columns) {
    const std::size_t n = columns ? x.size() / columns : 0;
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    auto row_less = [&](std::size_t a, std::size_t b) {
        for (std::size_t c = 0; c < columns; ++c)
            if (x[a * columns + c] != x[b * columns + c])
                return x[a * columns + c] < x[b * columns + c];
        return a < b; // equal positions in index order
    };
    auto row_equal = [&](std::size_t a, std::size_t b) {
        for (std::size_t c = 0; c < columns; ++c)
            if (x[a * columns + c] != x[b * columns + c]) return false;
        return true;
    };
    std::sort(order.begin(), order.end(), row_less);
    std::optional<std::pair<std::size_t, std::size_t>> first;
    for (std::size_t k = 1; k < n; ++k)
        if (row_equal(order[k - 1], order[k]) &&
            (!first || order[k - 1] < first->first ||
             (order[k - 1] == first->first && order[k] < first->second)))
            first = {order[k - 1], order[k]};
    return first;
}

IcsHeader read_ics_header(const std::string& path, const IcsRequest& request) {
    IcsHeader h;
    h.path = path;
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) refuse(path, "no such file");
    if (std::filesystem::is_directory(path, ec)) refuse(path, "is a folder, not an HDF5 file");
    if (!io::is_hdf5_file(path)) refuse(path, "not an HDF5 file (or not readable)");
    // Snapshots of this code carry checksums: every one is checked before use.
    try {
        io::verify_checksums(path);
    } catch (const io::CorruptFile& e) {
        refuse(path, e.problem);
    }
    auto attribute = [&](const std::string& group, const std::string& name) {
        return bad_input_on_error([&] { return io::read_attribute(path, group, name); });
    };

    const auto dim = attribute("Header", "Dimension");
    if (!dim || dim->size() != 1)
        refuse(path, "Header attribute Dimension is missing or not one number (1, 2 or 3)");
    if (!((*dim)[0] == 1 || (*dim)[0] == 2 || (*dim)[0] == 3))
        refuse(path, "Header attribute Dimension = " + number((*dim)[0]) + ": must be 1, 2 or 3");
    h.dimension = static_cast<int>((*dim)[0]);

    const auto box = attribute("Header", "BoxSize");
    if (!box || (box->size() != 3 && box->size() != 1))
        refuse(path, "Header attribute BoxSize is missing or not 3 lengths");
    for (int d = 0; d < 3; ++d)
        h.box_size[d] = box->size() == 1 ? (*box)[0] : (*box)[static_cast<std::size_t>(d)];
    for (int d = 0; d < h.dimension; ++d)
        if (!(std::isfinite(h.box_size[d]) && h.box_size[d] > 0))
            refuse(path, "Header attribute BoxSize[" + std::to_string(d) +
                             "] = " + number(h.box_size[d]) + ": must be positive and finite");

    if (request.periodic) {
        h.periodic = *request.periodic;
    } else {
        const auto periodic = attribute("RuntimePars", "PeriodicBoundariesOn");
        if (!periodic || periodic->size() != 1 || ((*periodic)[0] != 0 && (*periodic)[0] != 1))
            refuse(path, "RuntimePars attribute PeriodicBoundariesOn is missing or not 0 or 1 "
                         "(write it, or pass --periodic on|off)");
        h.periodic = (*periodic)[0] == 1;
    }

    const auto coords = shape_of(path, "Coordinates");
    if (!coords) refuse(path, "dataset PartType0/Coordinates is missing");
    if (coords->size() != 2 || (*coords)[1] != 3)
        refuse(path, "dataset PartType0/Coordinates is " + shape_text(*coords) +
                         ", expected N x 3 (x, y, z in every dimension)");
    h.particles = (*coords)[0];
    if (h.particles == 0) refuse(path, "dataset PartType0/Coordinates has zero particles");
    if (h.particles > std::size_t{UINT32_MAX})
        refuse(path, "dataset PartType0/Coordinates has more particles than the engine indexes");
    h.has_smoothing_lengths = shape_of(path, "SmoothingLengths").has_value();
    h.has_magnetic_field = shape_of(path, "MagneticFluxDensities").has_value();
    return h;
}

template <int Dim>
InitialConditions<Dim> read_initial_conditions(const IcsHeader& h, const IcsRequest& request,
                                               double hfact) {
    if (h.dimension != Dim)
        throw std::logic_error("read_initial_conditions: header dimension differs from Dim");
    const std::size_t n = h.particles;
    InitialConditions<Dim> ics;
    for (int d = 0; d < Dim; ++d) {
        ics.box.lo[d] = 0.0; // Coordinates are relative to the box corner
        ics.box.hi[d] = h.box_size[d];
        ics.box.periodic[d] = h.periodic;
    }

    auto x = read_checked(h, "Coordinates", 3, "particle positions");
    require_zero_past(h, "Coordinates", x, Dim, "positions past the dimension are not used");
    if (h.periodic)
        for (std::size_t i = 0; i < n; ++i)
            for (int d = 0; d < Dim; ++d) {
                double& xi = x[3 * i + d];
                const double L = h.box_size[d];
                if (xi < 0.0 || xi > L)
                    refuse(h.path, "dataset PartType0/Coordinates: first particle outside the "
                                   "periodic box at index " +
                                       std::to_string(i) + ": " + element("Coordinates", i, 3, d) +
                                       " = " + number(xi) + " is outside [0, " + number(L) +
                                       ") (BoxSize[" + std::to_string(d) + "] = " + number(L) +
                                       ")");
                if (xi == L) xi = 0.0; // the same point of a periodic box
            }
    if (const auto dup = first_duplicate_position(x, 3))
        refuse(h.path, "dataset PartType0/Coordinates: particles " + std::to_string(dup->first) +
                           " and " + std::to_string(dup->second) + " are at the same position (" +
                           number(x[3 * dup->first]) + ", " + number(x[3 * dup->first + 1]) + ", " +
                           number(x[3 * dup->first + 2]) + ")");

    const auto v = read_vector(h, "Velocities", "particle velocities");
    if (!request.mhd)
        require_zero_past(h, "Velocities", v, Dim,
                          "only MHD scenes carry 3 velocity components in 1D and 2D");
    const auto m = read_checked(h, "Masses", 1, "particle masses");
    require_positive(h, "Masses", m);

    std::vector<double> hs;
    if (h.has_smoothing_lengths) {
        hs = read_checked(h, "SmoothingLengths", 1, "");
        require_positive(h, "SmoothingLengths", hs);
        for (double& hi : hs)
            hi = engine_h_from_file(hi, request.kernel, Dim);
        ics.smoothing_lengths_from_file = true;
    } else {
        hs = guess_smoothing_lengths<Dim>(x, m, h, hfact);
    }

    std::vector<double> u;
    if (request.adiabatic) {
        u = read_checked(h, "InternalEnergies", 1,
                         "an adiabatic scene needs u; or pass --eos "
                         "isothermal");
        require_positive(h, "InternalEnergies", u);
    }
    std::vector<double> B;
    if (request.mhd)
        B = read_checked(h, "MagneticFluxDensities", 3, "--mhd needs the magnetic field B");

    std::vector<engine::ParticleId> ids;
    if (const auto shape = shape_of(h.path, "ParticleIDs")) {
        if (!((shape->size() == 1 && (*shape)[0] == n) ||
              (shape->size() == 2 && (*shape)[0] == n && (*shape)[1] == 1)))
            refuse(h.path, "dataset PartType0/ParticleIDs is " + shape_text(*shape) +
                               ", expected " + std::to_string(n));
        ids = bad_input_on_error([&] { return io::read_ids(h.path, "ParticleIDs"); });
        std::vector<std::size_t> order(n);
        std::iota(order.begin(), order.end(), std::size_t{0});
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
            return ids[a] != ids[b] ? ids[a] < ids[b] : a < b;
        });
        std::optional<std::pair<std::size_t, std::size_t>> first;
        for (std::size_t k = 1; k < n; ++k)
            if (ids[order[k - 1]] == ids[order[k]] && (!first || order[k - 1] < first->first))
                first = {order[k - 1], order[k]};
        if (first)
            refuse(h.path, "dataset PartType0/ParticleIDs: particles " +
                               std::to_string(first->first) + " and " +
                               std::to_string(first->second) + " share the id " +
                               std::to_string(ids[first->first]));
    }

    engine::FieldSet fields{Field::position, Field::velocity, Field::mass, Field::smoothing_length};
    if (request.adiabatic) fields.set(Field::internal_energy);
    if (request.mhd) fields.set(Field::B);
    auto& p = ics.particles;
    p.resize(n, fields);
    const int vcomps = request.mhd ? 3 : Dim;
    p.set_velocity_components(vcomps);
    for (int d = 0; d < Dim; ++d) {
        double* xd = p.col(Field::position, d);
        for (std::size_t i = 0; i < n; ++i)
            xd[i] = x[3 * i + d];
    }
    for (int c = 0; c < vcomps; ++c) {
        double* vc = p.col(Field::velocity, c);
        for (std::size_t i = 0; i < n; ++i)
            vc[i] = v[3 * i + c];
    }
    std::copy(m.begin(), m.end(), p.col(Field::mass));
    std::copy(hs.begin(), hs.end(), p.col(Field::smoothing_length));
    if (request.adiabatic) std::copy(u.begin(), u.end(), p.col(Field::internal_energy));
    if (request.mhd)
        for (int c = 0; c < 3; ++c) {
            double* bc = p.col(Field::B, c);
            for (std::size_t i = 0; i < n; ++i)
                bc[i] = B[3 * i + c];
        }
    if (!ids.empty()) p.ids() = ids;
    return ics;
}

template InitialConditions<1> read_initial_conditions<1>(const IcsHeader&, const IcsRequest&,
                                                         double);
template InitialConditions<2> read_initial_conditions<2>(const IcsHeader&, const IcsRequest&,
                                                         double);
template InitialConditions<3> read_initial_conditions<3>(const IcsHeader&, const IcsRequest&,
                                                         double);

} // namespace apps::run
