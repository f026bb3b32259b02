function ref_run(tir, infile, outfile, useMode, fittyp)
% Evaluate a .tir file with MFeval's Solver, unmodified, on the rows of infile (MFeval's inputsMF columns).
% The body of MFeval's mfeval.m without the wrapper: in Octave a function named like the package
% (mfeval) shadows the package's members, so this driver calls mfeval.readTIR and mfeval.Solver itself.
% fittyp > 0 sets FITTYP for a file that has none (a PAC2002 file is MF 5.2: 6).
p = mfeval.readTIR(tir);
if fittyp > 0
  p.FITTYP = fittyp;
end
x = csvread(infile);
s = mfeval.Solver;
o = s.fullSteadyState(p, x, useMode);
dlmwrite(outfile, o, 'precision', '%.17g');
end
