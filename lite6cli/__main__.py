from lite6cli.cli.main import main

main()
