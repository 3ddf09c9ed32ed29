% Evaluates MATLAB .fis files with Octave's fuzzy-logic-toolkit on whole files of points, all in
% one octave-cli process (Octave's start-up, ~0.4 s, is paid once; evalfis itself costs 2 to 30 ms a
% point, so the callers keep the point counts small):
%
%   octave-cli --norc --no-gui --quiet tests/oracle/octave_evalfis.m \
%       [--num-points N] FIS POINTS OUT [FIS POINTS OUT ...]
%
% POINTS: one point per line, the inputs in the .fis order, comma-separated, no header.
% OUT: one line per point, every output of evalfis comma-separated, printed with %.17g so a double
% survives the round trip, NaN as NaN. When readfis or evalfis fails, OUT holds one line "error: MESSAGE" and
% the next job runs: Octave refuses a whole batch for one bad point (an input outside its range)
% or one point where no Sugeno rule fires.
% --num-points: evalfis's third argument, the samples of a Mamdani output range,
% linspace(min, max, N); the toolkit's default is 101.
%
% The first line on standard output is "probor_on_path=K", K = exist("probor", "file"): the
% toolkit (0.4.6) has no function 'probor', the name MATLAB and fuzzylite give the probabilistic OR
% a + b - ab (its own name is 'algebraic_sum'), so a .fis with OrMethod='probor' stops evalfis
% with "invalid function handle, unable to find function for @probor" at the first OR rule. This
% driver then defines probor as the toolkit's algebraic_sum, the same function.
1;

function r = probor (x, y)
  if (nargin == 1)
    r = algebraic_sum (x);
  else
    r = algebraic_sum (x, y);
  endif
endfunction

function write_error (path, message)
  fid = fopen (path, "w");
  fprintf (fid, "error: %s\n", strrep (strtrim (message), "\n", " "));
  fclose (fid);
endfunction

args = argv ();
num_points = 101;
if (numel (args) >= 2 && strcmp (args{1}, "--num-points"))
  num_points = str2double (args{2});
  args = args(3:end);
endif
if (numel (args) == 0 || mod (numel (args), 3) != 0)
  fprintf (stderr, "usage: octave_evalfis.m [--num-points N] FIS POINTS OUT [FIS POINTS OUT ...]\n");
  exit (2);
endif
printf ("probor_on_path=%d\n", exist ("probor", "file"));
pkg load fuzzy-logic-toolkit
warning ("off", "all");  % algebraic_sum.m uses the '.+' operator that Octave 7 deprecates
for job = 1 : numel (args) / 3
  [fis_path, points_path, out_path] = deal (args{3 * job - 2 : 3 * job});
  try
    fis = readfis (fis_path);
    points = dlmread (points_path, ",");
    if (columns (points) != columns (fis.input))
      error ("%s has %d columns, the .fis %d inputs", points_path, columns (points), columns (fis.input));
    endif
    outputs = evalfis (points, fis, num_points);
    fid = fopen (out_path, "w");
    format = [repmat("%.17g,", 1, columns (outputs) - 1), "%.17g\n"];
    fprintf (fid, format, outputs');
    fclose (fid);
  catch err
    write_error (out_path, err.message);
  end_try_catch
endfor
