// raycast-gen-mpi: raycast-gen's command line, the table cast by the ranks of an MPI job
// (docs/scaling.md). Every rank parses the same argv and builds the same TableCaster (grid, mask,
// scene); band b of tiles (tile_cells rows) is cast and compressed, in column blocks of bounded
// size, by rank b mod N, and rank 0 writes the blocks in order through the same RayTableWriter
// calls as one process makes (write_encoded_tiles), so the file is byte-identical to
// raycast-gen's. The ranks send their
// encoded blocks to rank 0 with plain MPI_Send / MPI_Recv (one message per block: a header of
// index, checksum and size per tile, then the frames), no file per rank, no join step.
// Linked against OpenMPI in its own binary so that raycast-gen itself needs no MPI runtime;
// raycast-gen re-executes this one when it finds itself started by mpirun (main.cpp).
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <iostream>
#include <limits>
#include <sstream>
#include <thread>

#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/raycast/cli.hpp"

namespace fc = floorcast;
namespace fa = floorcast::artifacts;

namespace {

int g_rank = 0, g_size = 1;

// OpenMPI waits for a message by polling, a core at 100 % (measured: two ranks on this 2-core
// machine each took more CPU than the one-process cast, the waiting rank's share spent polling),
// which takes the CPU that the casting ranks need wherever ranks outnumber idle cores. The ranks
// wait by testing every millisecond instead; a band takes seconds, so the latency is nothing.
void wait_for(MPI_Request& request) {
  int done = 0;
  MPI_Test(&request, &done, MPI_STATUS_IGNORE);
  while (!done) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
  }
}

std::vector<std::uint8_t> pack(const std::vector<fa::EncodedTile>& tiles) {
  std::size_t n = 8 + tiles.size() * 16;
  for (const auto& t : tiles) n += t.bytes.size();
  std::vector<std::uint8_t> out(n);
  std::uint8_t* p = out.data();
  const std::uint64_t count = tiles.size();
  std::memcpy(p, &count, 8);
  p += 8;
  for (const auto& t : tiles) {
    const std::uint64_t index = t.index;
    const std::uint32_t crc = t.crc32c, size = std::uint32_t(t.bytes.size());
    std::memcpy(p, &index, 8);
    std::memcpy(p + 8, &crc, 4);
    std::memcpy(p + 12, &size, 4);
    p += 16;
  }
  for (const auto& t : tiles) {
    std::memcpy(p, t.bytes.data(), t.bytes.size());
    p += t.bytes.size();
  }
  return out;
}

std::vector<fa::EncodedTile> unpack(const std::vector<std::uint8_t>& in, int band) {
  auto bad = [&] { fc::core::fail("MPI: the message of tile band ", band, " is malformed"); };
  if (in.size() < 8) bad();
  std::uint64_t count = 0;
  std::memcpy(&count, in.data(), 8);
  if (count > (in.size() - 8) / 16) bad();
  std::vector<fa::EncodedTile> tiles(count);
  std::size_t at = 8 + count * 16;
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint8_t* h = in.data() + 8 + i * 16;
    std::uint64_t index = 0;
    std::uint32_t size = 0;
    std::memcpy(&index, h, 8);
    std::memcpy(&tiles[i].crc32c, h + 8, 4);
    std::memcpy(&size, h + 12, 4);
    if (size > in.size() - at) bad();
    tiles[i].index = std::size_t(index);
    tiles[i].bytes.assign(in.begin() + std::ptrdiff_t(at), in.begin() + std::ptrdiff_t(at + size));
    at += size;
  }
  if (at != in.size()) bad();
  return tiles;
}

fc::raycast::CastSummary cast_by_bands(const fa::OccupancyGrid& grid,
                                       const fc::raycast::CastOptions& options,
                                       const std::filesystem::path& out) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  if (options.layout != fa::RayTableLayout::Compact)
    fc::core::fail("under MPI the table is cast by tiles: use --layout compact (the default)");
  fc::raycast::TableCaster caster(grid, options);
  const fa::RayTableMeta& meta = caster.meta();
  const int T = meta.tile_cells, bands = meta.tile_rows(), rows = meta.geometry.rows();
  const int cols = meta.geometry.cols(), tile_cols = meta.tile_cols();
  // A band is cast and encoded in column blocks (as cast_table does), so a rank's memory does not
  // grow with the map's width; a block's tiles are one message, tagged with the band (messages
  // of one sender and tag arrive in order, MPI-3.1 §3.5).
  const int block = fc::raycast::column_block_tiles(meta, options);
  const std::size_t cell_bytes = std::size_t(meta.angles.count()) * meta.bytes_per_range();
  std::vector<std::uint8_t> buf(std::size_t(T) * std::size_t(block) * std::size_t(T) * cell_bytes);
  auto cast_block = [&](int b, int tc0, int tc1) {
    const int n = std::min(T, rows - b * T), c0 = tc0 * T, w = std::min(cols, tc1 * T) - c0;
    caster.cast_block(b * T, n, c0, w, buf.data());
    return fa::encode_tile_block(meta, caster.cast_mask(), b, tc0, tc1, buf.data());
  };
  std::uint64_t stored = 0;
  if (g_rank == 0) {
    fa::RayTableWriter writer(out, meta, caster.cast_mask());
    std::vector<std::uint8_t> msg;
    for (int b = 0; b < bands; ++b) {
      const int owner = b % g_size;
      for (int tc0 = 0; tc0 < tile_cols; tc0 += block) {
        const int tc1 = std::min(tile_cols, tc0 + block);
        if (owner == 0) {
          writer.write_encoded_tiles(b, tc0, tc1, cast_block(b, tc0, tc1));
        } else {
          MPI_Status st;
          for (int there = 0;;) {
            MPI_Iprobe(owner, b, MPI_COMM_WORLD, &there, &st);
            if (there) break;
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
          }
          int bytes = 0;
          MPI_Get_count(&st, MPI_BYTE, &bytes);
          msg.resize(std::size_t(bytes));
          MPI_Recv(msg.data(), bytes, MPI_BYTE, owner, b, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          writer.write_encoded_tiles(b, tc0, tc1, unpack(msg, b));
        }
      }
      if (options.progress)
        options.progress({std::min(rows, (b + 1) * T), rows, caster.rays_cast(),
                          std::chrono::duration<double>(Clock::now() - t0).count()});
    }
    stored = writer.stored_bytes();
    writer.commit();
  } else {
    for (int b = g_rank; b < bands; b += g_size)
      for (int tc0 = 0; tc0 < tile_cols; tc0 += block) {
        const std::vector<std::uint8_t> msg =
            pack(cast_block(b, tc0, std::min(tile_cols, tc0 + block)));
        if (msg.size() > std::size_t(std::numeric_limits<int>::max()))
          fc::core::fail("MPI: a block of tile band ", b, " is ", msg.size(),
                         " bytes, beyond one message");
        MPI_Request sent;
        MPI_Isend(msg.data(), int(msg.size()), MPI_BYTE, 0, b, MPI_COMM_WORLD, &sent);
        wait_for(sent);
      }
  }
  std::uint64_t mine[2] = {caster.rays_cast(), caster.rays_settled_exactly()}, all[2] = {0, 0};
  MPI_Request reduced;
  MPI_Ireduce(mine, all, 2, MPI_UINT64_T, MPI_SUM, 0, MPI_COMM_WORLD, &reduced);
  wait_for(reduced);
  fc::raycast::CastSummary s;
  s.buffer_bytes = buf.size();
  s.layout = meta.layout;
  s.cells = meta.geometry.cell_count();
  s.cells_cast = std::size_t(std::count(caster.cast_mask().begin(), caster.cast_mask().end(), 1));
  s.rays = all[0];
  s.rays_settled_exactly = all[1];
  s.segments = caster.segment_count();
  s.bytes = stored;
  s.raw_bytes = meta.table_bytes();
  s.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return s;
}

// A rank failing while casting ends the job (MPI_Abort): the others would wait for its bands,
// or it for theirs, forever. Rank 0's temporary file goes with its SIGTERM handler.
fc::raycast::CastSummary mpi_cast_table(const fa::OccupancyGrid& grid,
                                        const fc::raycast::CastOptions& options,
                                        const std::filesystem::path& out) {
  try {
    return cast_by_bands(grid, options, out);
  } catch (const std::exception& e) {
    std::cerr << "raycast-gen: rank " << g_rank << " of " << g_size << ": " << e.what() << "\n";
    std::cerr.flush();
    MPI_Abort(MPI_COMM_WORLD, 1);
    throw;
  }
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  fc::core::install_temporary_cleanup();
  // Rank 0 speaks for the job; the others' output is dropped unless they fail.
  std::ostringstream quiet_out, quiet_err;
  std::ostream& out = g_rank == 0 ? std::cout : quiet_out;
  std::ostream& err = g_rank == 0 ? std::cerr : quiet_err;
  int rc = fc::raycast::run_cli(argc, argv, out, err, g_rank == 0 && isatty(STDERR_FILENO) == 1,
                                mpi_cast_table);
  if (rc != 0 && g_rank != 0) std::cerr << "rank " << g_rank << ": " << quiet_err.str();
  if (g_size > 1) {
    // One failing rank fails the job: the others would wait for its bands forever.
    int any = rc != 0, worst = 0;
    MPI_Request reduced;
    MPI_Iallreduce(&any, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD, &reduced);
    wait_for(reduced);
    if (worst != 0 && rc == 0) rc = 1;
  }
  MPI_Finalize();
  return rc;
}
