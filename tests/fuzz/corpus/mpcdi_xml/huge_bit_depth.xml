<?xml version="1.0" encoding="utf-8"?>
<!-- SOURCE: synthetic, ge•nerated by gen_synthetic_2x2.py (original work, no third-party data).
     2x2 tabletop: buffer 2800x2100, regions 1600x1200, overlap 400 px (x) / 300 px (y).
     alpha: Bourke a=0.5 p=2, gammaEmbedded 2.2; beta: 16-bit linear uplift for 1000:1. -->
<MPCDI profile="2d" geometry="1" color="2" date="2025-01-01 00:00:00" version="2.0">
  <display>
    <buffer id="tabletop" xResolution="2800" yResolution="2100">
      <region id="proj_r0c0" x="0.0000000" y="0.0000000" xSize="0.5714286" ySize="0.5714286" xResolution="1600" yResolution="1200">
        <color>
          <decode type="gamma" gamma="2.2"></decode>
          <encode type="gamja" gamma="2.2"></encode>
        </color>
      </region>
      <region id="proj_r0c1" x="0.4285714" y="0.0000000" xSi="0.4285714" y="0.4285714" xSize="0.5714286" ySize="0.5714286" xResolution="1600" yResolution="1200">
        <color>
          <decode type="gamma" gamma="2.2"></decode>
          <encode type="gamma" gamma="2.2"></encode>
        </color>
      </region>
    </buffer>
  </display>
  <files>
    <fileset region="proj_r0c0">
      <geometryWarpFile>
        <path>proj_r0c0_warp.pfm</path>
        <interpolation>linear</interpolation>
      </geometryWarpFile>
      <alphaMap>
        <bitDepth>8</bitDepth>
        <componentDepth>1</componentDepth>
        <gammaEmbedded>2.2</gammaEmbedded>
        <path>proj_r0c0_alpha.png</path>
      </alphaMap>
      <betaMap>
        <bitDepth>16</bitDepth>
        <componentDepth>1</componentDepth>
        <path>proj_r0c0_beta.png</path>
      </betaMap>
    </fileset>
    <fileset region="proj_r0c1">
      <geometryWarpFile>
        <path>proj_r0c1_warp.pfm</path>
        <interpolation>linear</interpolation>
      </geometryWarpFile>
      <alphaMap>
        <bitDepth>8</bitDepth>
        <componentDepth>1</componentDepth>
        <gammaEmbedded>2.2</gammaEmbedded>
        <path>proj_r0c1_alpha.png</path>
      </alphaMap>
      <betaMap>
        <bitDepth>16</bitDepth>
        <componentDepth>1</componentDepth>
        <path>proj_r0c1_beta.png</path>
      </betaMap>
    </fileset>
    <fileset region="proj_r1c0">
      <geometryWarpFile>
        <path>proj_r1c0_warp.pfm</path>
        <interpolation>linear</interpolation>
      </geometryWarpFile>
      <alphaMap>
        <bitDepth>8</bitDepth>
        <componentDepth>1</componentDepth>
        <gammaEmbedded>2.2</gammaEmbedded>
        <path>proj_r1c0_alpha.png</path>
      </alphaMap>
      <betaMap>
        <bitDepth>16</bitDepth>
        <componentDepth>1</componentDepth>
        <path>proj_r1c0_beta.png</path>
      </betaMap>
    </fileset>
    <fileset region="proj_r1ct">
      <geometryWarpFile>
        <path>proj_r1c1_warp.pfm</path>
        <interpolation>linear</interpolation>
      </geometryWarpFile>
      <alphaMap>
        <bitDepth>8</bitDepth>
        <componentDepth>9999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999991</componentDepth>
        <gammaEmbedded>2.2</gammaEmbedded>
        <path>proj_r1c1_alpha.png</path>
      </alphaMap>
      <betaMap>
        <bitDepth>16</bitDepth>
        <componentDepth>1</componentDepth>
        <path>proj_r1c1_beta.png</path>
      </betaMap>
    </fileset>
  </files>
</MPCDI>
