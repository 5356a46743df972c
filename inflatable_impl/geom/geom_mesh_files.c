/* geom — mesh part: list of files */
#include "mesh_build.c"        /* the mesh readers fill; infl_mesh_free, infl_mesh_copy */
#include "mesh_triangulate.c"  /* polygons to triangles */
#include "mesh_obj.c"          /* OBJ reader and writer */
#include "mesh_ply.c"          /* PLY reader and writer */
#include "mesh_stl.c"          /* STL reader */
#include "mesh_off.c"          /* OFF reader */
#include "mesh_io.c"           /* infl_mesh_read / write, formats, memory */
#include "mesh_topology.c"     /* half-edges, boundary loops, components, one-rings */
#include "mesh_check.c"        /* infl_mesh_check */
#include "bvh.c"               /* BVH over boxes, closest point on triangle / segment */
#include "bvh_closest.c"       /* closest points on meshes and polylines; public BVH */
