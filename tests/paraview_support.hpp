#pragma once
// What the ParaView tests share (test_field_writer.cpp, test_solid_3d.cpp): the head of their
// pvpython scripts — the imports and a walk over a reader's output down to its data sets
// (ParaView's XDMF readers give nested multiblock / multipiece sets). Whether pvpython is there:
// have_tool("pvpython").
#include "installed_tools.hpp"

inline constexpr const char* pvpython_prelude = R"(import sys
from paraview import simple as pv
from paraview import servermanager as sm
def leaves(d):
    if d.IsA('vtkMultiBlockDataSet'):
        for i in range(d.GetNumberOfBlocks()): yield from leaves(d.GetBlock(i))
    elif d.IsA('vtkMultiPieceDataSet'):
        for i in range(d.GetNumberOfPieces()): yield from leaves(d.GetPiece(i))
    elif d is not None: yield d
)";
