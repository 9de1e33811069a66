// Halo exchange for populations streamed by the push sweep (lbm/stream_collide.hpp).
//
// After the sweep, a population that left this rank's box sits in a ghost node of the
// destination field. The exchange moves exactly those values, and no others, to the rank
// that owns the node: for the region beyond each of the 26 faces, edges and corners, only the
// populations whose velocity points into that region, and for each of them only the ghost
// nodes that an owned node streamed into. Every owned node's population therefore arrives
// from exactly one place. Beyond a wall (MPI_PROC_NULL) nothing is sent: the ghost values
// stay where the wall treatment (boundary/walls.hpp) reads them.
//
// The pull variant serves in-place streaming (lbm/stream_collide_aa.hpp): after the even
// sweep nothing has left the box, and the odd sweep reads, in the ghost layer, the slots that
// the neighbours' boundary nodes hold. It moves the same slots the other way: the owned
// slabs of the push's receiver to the ghost slabs of the push's sender.
#pragma once

#include <mpi.h>

#include <vector>

#include "winglbm/grid/field.hpp"
#include "winglbm/parallel/decomposition.hpp"

namespace winglbm {

template <class T>
class PopulationHalo {
 public:
  enum class Move { push, pull };

  PopulationHalo(const Decomposition& decomposition, const Field<T>& layout);
  // Non-blocking: posts all receives, packs and sends, waits, unpacks.
  void exchange(Field<T>& f) { move(f, Move::push); }
  void pull(Field<T>& f) { move(f, Move::pull); }
  std::size_t bytes_per_exchange() const;  // sent by this rank

  // The same in three parts, so that a sweep can run while the messages fly (Level::step):
  // begin posts the receives and touches no field; send packs the slabs and posts the sends;
  // finish makes the copies of a rank that is its own neighbour, waits and unpacks. Between
  // send and finish the field may change only where no slab lies; test() lets MPI progress
  // the messages meanwhile (MPI_Testall).
  void begin(Move move);
  void send(const Field<T>& f);
  void test();
  void finish(Field<T>& f);

  // A periodic x axis with one rank along it makes this rank its own neighbour along x: its
  // copies go from one end of each row to the other end of the same row, a strided pass over
  // every row of the box when finish() makes them after the sweep. A sweep that goes plane by
  // plane can make them itself while the rows are in cache: begin_copying_x_by_planes()
  // (between begin and finish) takes them out of finish(), and copy_x_planes(f, z_lo, z_hi)
  // makes those of planes [z_lo, z_hi) (each plane once, all of them before finish). After a
  // pull a plane's copies may be made once its own rows are swept; after a push once the
  // planes z - 1 .. z + 1 are (its ghost values come from them). After a pull a row's copies
  // go from one end of the row to the other and nothing else writes them, so they may also be
  // made row by row, right after the row's own sweep (copy_x_row, in L1): each row once,
  // instead of its planes' copy_x_planes. After an in-place push (the odd sweep,
  // stream_collide_aa.hpp) the values a row pushed out of the x ends land in the ghost ends of
  // the rows beside it, and their owned slots at the other ends are written by that same row's
  // ghost lanes and by nothing else: copy_x_row copies them too right after the row's sweep
  // (each row once, instead of copy_x_planes).
  bool has_x_self() const { return has_x_self_; }
  void begin_copying_x_by_planes() { x_by_planes_ = true; }
  void copy_x_planes(Field<T>& f, int z_lo, int z_hi) const;
  void copy_x_row(Field<T>& f, int y, int z) const;
  // The same copies of `move` outside a move of the exchange (begin .. finish): for a sweep
  // that makes two steps in one pass (Level::step_pair), whose pulled and pushed rows mingle.
  void copy_x_row(Field<T>& f, int y, int z, Move move) const;

 private:
  void move(Field<T>& f, Move move);
  struct Link;
  void copy_self(Field<T>& f, const Link& l, int z_lo, int z_hi) const;
  struct Slab {
    int population;
    Box box;  // local node coordinates (ghosts at -1 and n)
  };
  // Direction d: ghost values beyond d go to the neighbour in d; the neighbour in -d sends
  // its values beyond d, which land on this rank's owned nodes facing -d. Tag: index of d.
  struct Link {
    int to = MPI_PROC_NULL, from = MPI_PROC_NULL, tag = 0;
    bool x_self = false;     // its own neighbour, direction (+-1, 0, 0): copies within rows
    std::vector<Slab> send;  // ghost nodes of this rank
    std::vector<Slab> recv;  // owned nodes of this rank
    std::size_t send_count = 0, recv_count = 0;
  };
  MPI_Comm comm_;
  int rank_;
  std::vector<Link> links_;
  std::vector<std::vector<T>> send_buf_, recv_buf_;
  std::vector<MPI_Request> requests_;
  int posted_ = 0;        // requests_ in flight
  bool in_move_ = false;  // between begin and finish
  bool has_x_self_ = false;
  bool x_by_planes_ = false;  // this move's x self-copies made by copy_x_planes
  Move move_ = Move::push;
};

}  // namespace winglbm
